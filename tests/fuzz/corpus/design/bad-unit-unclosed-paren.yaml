# Rule: unit with an unclosed parenthesis
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  aligning_torque_steer: 0.25 deg/(100 N*m
  tyre:
    pneumatic_trail: 25 mm
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
