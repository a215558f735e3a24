# Rule: cg_to_front_axle must be less than the wheelbase
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 3.0 m
  wheelbase: 2.7 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
