# A design with typical mistakes, for the README tour of `kcsteer check`.
vehicle:
  mass: 1650 kgs
  yaw_inertia: 2750
  cg_to_front_axle: 1.08 m
  wheel_base: 2.78 m
front:
  axle_cornering_stiffness: 80 kN
rear:
  axle_cornering_stiffness: 75 kN/rad
  roll_steer: nan
