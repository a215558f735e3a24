# Rule: steering.valve_curves needs steering.rack_piston_area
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
  torsion_bar_stiffness: 1.5 N*m/deg
  rack_c_factor: 48 mm/rev
  valve_curves:
    - {speed: 0 km/h, torque: [0, 2, 4], pressure: [0, 1, 4]}
    - {speed: 100 km/h, torque: [0, 2, 4], pressure: [0, 0.5, 3]}
