# Rule: exactly one cornering-stiffness source per axle
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
  tyre:
    cornering_stiffness: 1080 N/deg
rear:
  axle_cornering_stiffness: 100 kN/rad
