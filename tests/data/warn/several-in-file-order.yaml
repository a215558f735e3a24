# Several implausible values: the warnings come in file order, each at its value.
name: several slips
vehicle:
  mass: 1600 kg
  yaw_inertia: 2650 kg*m^2
  cg_to_front_axle: 1.05 m
  wheelbase: 27.75 m            # a misplaced decimal point
  cg_height: 5.5 m
front:
  track: 1.58 m
  axle_cornering_stiffness: 120 kN/rad
  roll_steer: 50 %              # 5 % meant
  lateral_force_steer: 3 deg/kN
rear:
  track: 1.57 m
  axle_cornering_stiffness: 110 kN/rad
  tyre: {pneumatic_trail: 250 mm}
  roll_steer: -5 %
  aligning_torque_steer: 8 deg/100Nm
roll:
  gradient: 36 deg/g
  stiffness_distribution_front: 62 %
steering:
  ratio: 35
  kingpin_inclination: 13 deg
  lock: 80 deg
