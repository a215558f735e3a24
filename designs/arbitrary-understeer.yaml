# "Arbitrary vehicle", understeer variant, from the 2-DOF handling-model lecture notes "Handling -
# Fundamentals" (Wheel Dictionary, "2 DOF Handling Model"), "steady cornering results for an
# arbitrary vehicle":
# m 1 t, I 1.5 t*m^2, Cf = Cr = 53 kN/rad, wheelbase 2.5 m, with the CG moved to
# a = 1.15 m, b = 1.35 m for the understeer case. The notes print for it: bCr - aCf +10.6 kN*m/rad,
# K +0.85 deg/g, Ucrit - (none) (the table's forward speed, U = 20 m/s, is a run condition,
# not a design key).
# A 2-DOF-only design: axle cornering stiffnesses only (tests/unit/test_seeds.c checks the
# printed results).
name: Arbitrary vehicle, understeer
description: Arbitrary vehicle of a linear handling case study, a = 1.15 m, b = 1.35 m
vehicle:
  mass: 1 t
  yaw_inertia: 1.5 t*m^2
  cg_to_front_axle: 1.15 m
  cg_to_rear_axle: 1.35 m
  wheelbase: 2.5 m
front:
  axle_cornering_stiffness: 53 kN/rad
rear:
  axle_cornering_stiffness: 53 kN/rad
