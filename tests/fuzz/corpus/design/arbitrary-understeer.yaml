# "Arbitrary vehicle", understeer variant, from seed 000 page 24 ("steady cornering results for an
# arbitrary vehicle", Wheel Dictionary 2 DOF Handling Model, 07_-_Handling_-_Fundamentals.pdf):
# m 1 t, I 1.5 t*m^2, Cf = Cr = 53 kN/rad, wheelbase 2.5 m, with the CG moved to
# a = 1.15 m, b = 1.35 m for the understeer case. Seed 000 prints for it: bCr - aCf +10.6 kN*m/rad,
# K +0.85 deg/g, Ucrit - (none) (the table's forward speed, U = 20 m/s, is a run condition,
# not a design key).
# Seed-style design: axle cornering stiffnesses only.
name: Arbitrary vehicle, understeer (seed 000)
description: Seed 000 page 24 arbitrary vehicle, a = 1.15 m, b = 1.35 m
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
