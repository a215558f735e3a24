# kcsteer fuzz regression: 1e-400 underflows to 0; `kcsteer check` accepted it as 0 until 5eaf24a, now refused
# 1949 Buick: the understeering car of seed 000's linear handling case study.
# Source: seed 000 ("2 DOF Handling Model", Wheel Dictionary, 07_-_Handling_-_Fundamentals.pdf),
# page 34 "Vehicle parameters" table (1949 Buick column); seed 000 quotes
# stability margin 15.15 kN*m/rad and K 0.91 deg/g for it. Values exactly as printed, in the printed units.
# Seed-style design: the 2-DOF model only knows the two AXLE cornering stiffnesses
# (both tyres, load independent); no K&C, roll or steering data.
name: 1949 Buick (seed 000)
description: Seed 000 linear handling case study, 1949 Buick column
vehicle:
  mass: 2.045 t
  yaw_inertia: 5.428 t*m^2
  cg_to_front_axle: 1.488 m
  cg_to_rear_axle: 1.712 m
  wheelbase: 3.200 m
front:
  lateral_force_steer: 1e-400 deg/kN
  axle_cornering_stiffness: 77.85 kN/rad
rear:
  axle_cornering_stiffness: 76.51 kN/rad
