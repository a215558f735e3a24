# Rule: a steering arm needs the rack c-factor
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
rear:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
steering:
  steering_arm: 120 mm
