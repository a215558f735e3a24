# Rule: a measured value's `as` is gradient or table
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  wheelbase: 2.7 m
front:
  axle_cornering_stiffness: 100 kN/rad
  roll_steer: {from: ../../../data/sedan-kc.csv, test: roll, as: curve}
rear:
  axle_cornering_stiffness: 100 kN/rad
roll:
  gradient: 4 deg/g
