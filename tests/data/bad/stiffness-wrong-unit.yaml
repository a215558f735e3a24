# Rule: cornering stiffness must be N/rad (a stiffness) or 1/rad (a coefficient)
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  tyre:
    cornering_stiffness: 1080 N
rear:
  axle_cornering_stiffness: 100 kN/rad
