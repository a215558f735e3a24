# 1949 Buick: the understeering car of a classic linear (2-DOF) handling case study, beside the
# Ferrari Monza (designs/ferrari-monza.yaml).
# Source: the 2-DOF handling-model lecture notes "Handling - Fundamentals" (Wheel Dictionary,
# "2 DOF Handling Model"), "Vehicle parameters" table (1949 Buick column), which quotes
# stability margin 15.15 kN*m/rad and K 0.91 deg/g for it. Values exactly as printed, in the printed units;
# tests/unit/test_seeds.c checks kcsteer against the results the notes print.
# A 2-DOF-only design: the model only knows the two AXLE cornering stiffnesses
# (both tyres, load independent); no K&C, roll or steering data.
name: 1949 Buick
description: Linear handling case study, 1949 Buick column
vehicle:
  mass: 2.045 t
  yaw_inertia: 5.428 t*m^2
  cg_to_front_axle: 1.488 m
  cg_to_rear_axle: 1.712 m
  wheelbase: 3.200 m
front:
  axle_cornering_stiffness: 77.85 kN/rad
rear:
  axle_cornering_stiffness: 76.51 kN/rad
