# Rule: total roll stiffness must exceed the gravity roll moment m g h1
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  cg_height: 0.55 m
front:
  roll_stiffness: 50 N*m/deg
  axle_cornering_stiffness: 100 kN/rad
rear:
  roll_stiffness: 50 N*m/deg
  axle_cornering_stiffness: 100 kN/rad
