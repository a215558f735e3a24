# Passes check; cannot be analysed: a 3 m front pneumatic trail puts the front tyre force behind
# the rear axle, so the front axle's share of the lateral force changes sign.
name: Pneumatic trail longer than the wheelbase
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
  tyre:
    pneumatic_trail: 3 m
rear:
  axle_cornering_stiffness: 100 kN/rad
steering:
  ratio: 16
