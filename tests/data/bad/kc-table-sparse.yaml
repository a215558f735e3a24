# Rule: a K&C table taken from a rig file (as: table) needs at least 21 points on each stroke
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  wheelbase: 2.7 m
front:
  axle_cornering_stiffness: 100 kN/rad
  roll_steer: {from: ../kc-ref/roll-sparse.csv, window: 0.5 deg, as: table}
rear:
  axle_cornering_stiffness: 100 kN/rad
roll:
  gradient: 4 deg/g
