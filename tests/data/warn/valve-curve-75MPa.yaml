# A valve curve typed in bar but labelled MPa: 750 bar is 75 MPa, five times a pump's
# relief pressure. Legal, but a production power-steering valve never reaches it.
name: valve curve in the wrong unit
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front: {axle_cornering_stiffness: 120 kN/rad}
rear: {axle_cornering_stiffness: 110 kN/rad}
steering:
  ratio: 15.5
  torsion_bar_stiffness: 1.5 N*m/deg
  rack_c_factor: 48 mm/rev
  rack_piston_area: 804 mm^2
  valve_curve:
    torque:   [0, 1, 2, 3, 4, 5, 6]
    pressure: [0, 0.5, 3, 10, 26, 54, 75]      # MPa
