# Rule: valve curve lists hold at most 64 points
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
  rack_piston_area: 804 mm^2
  valve_curve:
    torque: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64]
    pressure: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64]
