# Rule: roll_camber needs camber stiffness and roll.gradient, or roll stiffnesses and cg_height
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  roll_camber: 60 %
  tyre:
    camber_stiffness: 45 N/deg
  axle_cornering_stiffness: 100 kN/rad
