# Ferrari Monza: the near-neutral car of seed 000's linear handling case study.
# Source: seed 000 ("2 DOF Handling Model", Wheel Dictionary, 07_-_Handling_-_Fundamentals.pdf),
# page 34 "Vehicle parameters" table (Ferrari Monza column); seed 000 quotes
# stability margin 3.20 kN*m/rad and K 0.05 deg/g for it. Values exactly as printed, in the printed units.
# Seed-style design: the 2-DOF model only knows the two AXLE cornering stiffnesses
# (both tyres, load independent); no K&C, roll or steering data.
name: Ferrari Monza (seed 000)
description: Seed 000 linear handling case study, Ferrari Monza column
vehicle:
  mass: 1.008 t
  yaw_inertia: 1.031 t*m^2
  cg_to_front_axle: 1.234 m
  cg_to_rear_axle: 1.022 m
  wheelbase: 2.256 m
front:
  axle_cornering_stiffness: 117.44 kN/rad
rear:
  axle_cornering_stiffness: 144.93 kN/rad
