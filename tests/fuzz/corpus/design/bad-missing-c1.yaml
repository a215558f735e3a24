# Rule: cornering_stiffness as {c1, c2} needs c1
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  cg_height: 0.55 m
front:
  track: 1.5 m
  tyre:
    cornering_stiffness: {c2: -1.0e-5 1/(deg*N)}
rear:
  axle_cornering_stiffness: 100 kN/rad
