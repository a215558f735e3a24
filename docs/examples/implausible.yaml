# A valid design with two slips that no production vehicle has: the valve curve was typed
# in bar but labelled MPa (75 MPa at 6 N*m), and the rack friction has a wrong exponent.
# `kcsteer check` loads it and warns (docs/design-format.md "Plausible ranges");
# `kcsteer check --strict` refuses it.
name: Implausible sedan
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front: {axle_cornering_stiffness: 120 kN/rad}
rear: {axle_cornering_stiffness: 110 kN/rad}
steering:
  ratio: 15.5
  torsion_bar_stiffness: 1.5 N*m/deg
  rack_c_factor: 48 mm/rev
  rack_piston_area: 804 mm^2
  rack_friction: 1.5e5 N
  valve_curve:
    torque:   [0, 1, 2, 3, 4, 5, 6]
    pressure: [0, 0.5, 3, 10, 26, 54, 75]
