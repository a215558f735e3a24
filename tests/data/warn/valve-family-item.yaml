# One curve of a speed-indexed family in the wrong unit: the warning names the item.
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front: {axle_cornering_stiffness: 120 kN/rad}
rear: {axle_cornering_stiffness: 110 kN/rad}
steering:
  ratio: 15.5
  torsion_bar_stiffness: 1.5 N*m/deg
  rack_c_factor: 48 mm/rev
  rack_piston_area: 804 mm^2
  valve_curves:
    - {speed: 0 km/h,   torque: [0, 2, 4, 6], pressure: [0, 0.45, 3.6, 9.0]}
    - {speed: 60 km/h,  torque: [0, 2, 4, 6], pressure: [0, 3, 26, 86]}
    - {speed: 120 km/h, torque: [0, 2, 4, 6], pressure: [0, 0.18, 1.6, 6.5]}
