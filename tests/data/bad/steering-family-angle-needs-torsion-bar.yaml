# Rule: a valve_curves item given by angle needs steering.torsion_bar_stiffness
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
steering:
  ratio: 15.5
  rack_c_factor: 48 mm/rev
  rack_piston_area: 804 mm^2
  valve_curves:
    - {speed: 0 km/h, angle: [0, 1, 3], pressure: [0, 1, 4]}
    - {speed: 100 km/h, angle: [0, 1, 3], pressure: [0, 0.5, 3]}
