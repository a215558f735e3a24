# Rule: every schema, range and cross-field problem after a clean parse is reported in one run
vehicle:
  mass: -1500 kg
  yaw_inertia: 2500 kg/m^2
  cg_to_front_axle: 1.2 m
  cg_to_front_axle: 1.3 m
  wheelbase: "2.7 m"
  colour: red
front:
  axle_cornering_stiffness: 100 kN/rad
  roll_steer: 4 %
  tyre:
    pneumatic_trail: .nan
rear:
  axle_cornering_stifness: 100 kN/rad
roll:
  stiffness_distribution_front: 0x10
steering:
  kc_includes_steering_compliance: yes please
