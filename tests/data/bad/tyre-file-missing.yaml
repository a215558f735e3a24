# Rule: a tyre.property_file must exist (relative to the design file)
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  tyre:
    property_file: no-such-tyre.tir
