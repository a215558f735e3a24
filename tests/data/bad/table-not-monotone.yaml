# Rule: the y column of a K&C table is monotone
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
  roll_steer: {roll: [0, 1, 2, 3], steer: [0, 0.05, 0.03, 0.1]}
rear:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
roll:
  gradient: 3.5 deg/g
