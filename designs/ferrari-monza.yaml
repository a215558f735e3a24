# Ferrari Monza: the near-neutral car of a classic linear (2-DOF) handling case study, beside the
# 1949 Buick (designs/buick-1949.yaml).
# Source: the 2-DOF handling-model lecture notes "Handling - Fundamentals" (Wheel Dictionary,
# "2 DOF Handling Model"), "Vehicle parameters" table (Ferrari Monza column), which quotes
# stability margin 3.20 kN*m/rad and K 0.05 deg/g for it. Values exactly as printed, in the printed units;
# tests/unit/test_seeds.c checks kcsteer against the results the notes print.
# A 2-DOF-only design: the model only knows the two AXLE cornering stiffnesses
# (both tyres, load independent); no K&C, roll or steering data.
name: Ferrari Monza
description: Linear handling case study, Ferrari Monza column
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
