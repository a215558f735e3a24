# Rule: each curve of a valve family has speed, torque (or angle) and pressure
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
  torsion_bar_stiffness: 1.5 N*m/deg
  rack_c_factor: 48 mm/rev
  rack_piston_area: 800 mm^2
  valve_curves:
    - {speed: 0, torque: [0, 2, 4], pressure: [0, 1, 8]}
    - {sped: 80 km/h, torque: [0, 2, 4]}
    - {speed: 120 km/h, torque: [0, 2, 4], pressure: [0, 1]}
