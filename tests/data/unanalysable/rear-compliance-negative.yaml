# Passes check; cannot be analysed: the rear lateral-force steer (-3 deg/kN per wheel, into the
# turn) gives the rear axle more steer than its tyres give slip, so Dr is negative.
name: Rear lateral-force steer outweighs the tyres
vehicle:
  mass: 1000 kg
  yaw_inertia: 1500 kg*m^2
  cg_to_front_axle: 1.15 m
  cg_to_rear_axle: 1.35 m
front:
  axle_cornering_stiffness: 53 kN/rad
rear:
  axle_cornering_stiffness: 53 kN/rad
  lateral_force_steer: -3 deg/kN
steering:
  ratio: 16
