# Rule: a valve curve given by angle needs the torsion-bar stiffness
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
  ratio: 15
  rack_c_factor: 48 mm/rev
  rack_piston_area: 800 mm^2
  valve_curve:
    angle: [0, 1, 2, 3]
    pressure: [0, 0.3, 2, 6]
