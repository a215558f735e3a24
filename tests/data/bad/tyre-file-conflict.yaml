# Rule: tyre.property_file gives the tyre values: not together with cornering_stiffness
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
front:
  tyre:
    property_file: ../../../data/205-55R16-mf52.tir
    cornering_stiffness: 1100 N/deg
rear:
  axle_cornering_stiffness: 100 kN/rad
