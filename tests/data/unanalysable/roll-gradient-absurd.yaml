# Passes check; cannot be analysed: a 60 deg/g roll gradient with 50 % roll steer into the turn
# on the front axle steers it into the turn by 30 deg/g, far more than the tyres' slip.
name: Absurd roll gradient
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  cg_height: 0.55 m
front:
  axle_cornering_stiffness: 100 kN/rad
  roll_steer: -50 %
rear:
  axle_cornering_stiffness: 100 kN/rad
roll:
  gradient: 60 deg/g
steering:
  ratio: 16
