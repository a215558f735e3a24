# Rule: every number is 0 or of a size from 1e-12 to 1e12 in SI units
vehicle:
  mass: 1e-300 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
