# Rule: an anti-roll bar needs its length and lever arm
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
  spring_rate: 30 N/mm
  anti_roll_bar: {diameter: 22 mm, lever_arm: 180 mm}
rear:
  track: 1.55 m
  tyre:
    cornering_stiffness: 1200 N/deg
  roll_stiffness: 800 N*m/deg
