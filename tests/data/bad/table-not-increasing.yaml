# Rule: the x column of a K&C table increases strictly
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
  lateral_force_steer: {force: [0, 1000, 1000, 3000], steer: [0, 0.03, 0.05, 0.09]}
rear:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
