# Rule: a tyre.property_file must read cleanly; its finding is reported at the key
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  tyre: {property_file: ../bad-tir/nan-value.tir}
rear:
  axle_cornering_stiffness: 100 kN/rad
