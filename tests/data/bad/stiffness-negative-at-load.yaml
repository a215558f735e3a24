# Rule: C(Fz) = c1 Fz + c2 Fz^2 must be positive at the static tyre load
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  cg_height: 0.55 m
front:
  track: 1.5 m
  tyre:
    cornering_stiffness: {c1: 0.1 1/deg, c2: -1.0e-4 1/(deg*N)}
rear:
  axle_cornering_stiffness: 100 kN/rad
