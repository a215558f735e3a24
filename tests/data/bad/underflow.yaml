# Rule: a non-zero number too small for a double (underflow) is refused, not read as 0
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.1 m
  wheelbase: 2.7 m
front:
  axle_cornering_stiffness: 80 kN/rad
  lateral_force_steer: 1e-400 deg/kN
rear:
  axle_cornering_stiffness: 80 kN/rad
