# Rule: two of cg_to_front_axle, cg_to_rear_axle, wheelbase are needed
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  wheelbase: 2.7 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
