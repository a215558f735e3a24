# Rule: an alias is checked at the key that uses it
vehicle:
  mass: &m 1500 kg
  yaw_inertia: *m
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
