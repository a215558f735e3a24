# Rule: list items too: every number is 0 or of a size from 1e-12 to 1e12 in SI units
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
  torsion_bar_stiffness: 1.8 N*m/deg
  rack_c_factor: 48 mm/rev
  rack_piston_area: 780 mm^2
  valve_curve:
    torque: [0, 1, 2, 3]
    pressure: [0, 0.05, 1e300, 1.0]
