# Rule: a K&C table has as many points in each column
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.1 m
  wheelbase: 2.7 m
  cg_height: 0.55 m
front:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
  roll_steer: {roll: [0, 1, 2] , steer: [0, 0.05, 0.1, 0.15] }
rear:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
roll:
  gradient: 3.5 deg/g
