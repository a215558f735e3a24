# Modern front-drive mid-size sedan: MacPherson strut front, multilink rear, hydraulic
# power steering. A complete reference design that uses every key of the schema (the
# alternatives that cannot be given together are in commented-out blocks below).
#
# It is a plausible composite, NOT a measured car. Sources for the values:
#   [P10]  docs/physics.md section 10: K&C design ranges (roll steer f 3-6.5 %,
#          r -8 to -3 % as rear roll UNDERsteer; roll camber f 80-90 %, r 50-65 %;
#          Fy steer f 0.008-0.05, r 0.015-0.04 deg/kN; Fy camber f 0.1-0.3,
#          r 0.15-0.4 deg/kN; Mz steer f 0.2-0.4, r 0.06-0.1 deg/100Nm; roll gradient
#          3.5-3.8 deg/g) [indicative]; Minaker EoM_samples (tyre trails 24-25 mm,
#          Mz steer f 0.235 deg/100Nm, Fy steer f 0.058 deg/kN).
#   [TSX]  kktse: 2007 Acura TSX Df 6.7, Dr 3.1, K 3.6 deg/g; steering ratio 14.8.
#   [PS]   indicative hydraulic rotary-valve values (docs/physics.md 7.1): power-assist pressure 0..~8.6 MPa over 0..6 N*m of
#          torsion-bar torque and 0..4 deg of valve angle (=> ~1.5 N*m/deg torsion bar).
#   [P75]  docs/physics.md 7.5: torsion bars 1.5-2.5 N*m/deg; ratios 14.8-16.
#   [Alt]  Altair MotionView K&C outputs: units %, deg/kN, deg/100Nm, per wheel,
#          parallel load case.
#   [P83]  docs/physics.md 8.3: characteristic speed of current cars ~65-100 km/h.
#
# Sign conventions (docs/design-format.md): steer OUT OF THE TURN is positive on BOTH
# axles, so a negative rear steer entry is an understeer effect; camber is relative to
# the ground, positive leaning toward the outside of the turn; lateral-force and
# aligning-torque compliances are per wheel, parallel load case.
#
# Hand check (0 g; the kcsteer budget agrees to the printed digit): static tyre loads
# 4877 N front, 2968 N rear; C(Fz) 1080 / 725 N/deg per tyre; derived roll gradient
# 3.61 deg/g; steering stiffness 416 N*m/deg; Df 6.61, Dr 3.96, K 2.64 deg/g
# (steering compliance 1.13 of it); characteristic speed 87 km/h [P83]; on-centre
# torque gradient ~27 N*m/g. At 0.3 g the assist stiffens the steering and K falls to
# ~1.75 deg/g. Inner wheels keep 2070 N (f) and 1170 N (r) at 0.8 g.
name: Mid-size FWD sedan (MacPherson / multilink), reference
description: >-
  Composite modern front-drive mid-size sedan with hydraulic power steering; plausible
  values from public K&C ranges, not a measured vehicle.

vehicle:
  mass: 1600 kg                  # kerb + 2 occupants, C/D-segment sedan
  yaw_inertia: 2650 kg*m^2       # ~0.91 m a b, a typical dynamic index for sedans
  cg_to_front_axle: 1.050 m      # 62 % front weight, usual for a transverse FWD
  wheelbase: 2.775 m             # b = 1.725 m is derived
  cg_height: 0.55 m

front:                           # MacPherson strut
  track: 1.580 m
  roll_centre_height: 70 mm      # MacPherson: typically 50-100 mm at design height
  roll_stiffness: 1350 N*m/deg   # springs + anti-roll bar; 62.8 % of the total
  tyre:                          # 215/55 R17 all-season, one of the pair
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
                                 # C(4877 N) = 1080 N/deg (cornering coefficient
                                 # 0.22 /deg); slope c1 + 2 c2 Fz > 0 up to 11.7 kN
    camber_stiffness: 0.012 1/deg  # per N of load: 58.5 N/deg at static load,
                                   # Cgamma/Calpha = 0.054 (radial tyre)
    parking_torque: 200 N*m      # scrub torque at standstill: (2/3) mu Fz a, mu 0.8, a 0.08 m
    pneumatic_trail: 28 mm       # Minaker sample ~24-25 mm; a little higher on a
                                 # lightly-loaded-per-width front tyre
  roll_steer: 4 %                # [P10] 3-6.5 %: front steers OUT of the turn in roll
                                 # (roll understeer; K&C: outer wheel toes out in jounce)
  roll_camber: 85 %              # [P10] 80-90 %: a strut leans out with the body
  lateral_force_steer: 0.03 deg/kN   # [P10] 0.008-0.05; toe-out of the loaded wheel
  lateral_force_camber: 0.25 deg/kN  # [P10] 0.1-0.3; strut bending dominates
  aligning_torque_steer: 0.25 deg/100Nm  # [P10] 0.2-0.4; Minaker 0.235; rack held
  aligning_torque_camber: 0.05 deg/100Nm

rear:                            # multilink (a twist beam would be ~-2 % roll steer,
                                 # ~90 % roll camber)
  track: 1.570 m
  roll_centre_height: 110 mm
  roll_stiffness: 800 N*m/deg    # total 2150 N*m/deg = 17x m g h1 (127 N*m/deg)
  tyre:                          # same 215/55 R17
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
                                 # C(2968 N) = 725 N/deg (0.244 /deg)
    camber_stiffness: 45 N/deg   # as a value: Cgamma/Calpha = 0.062
    pneumatic_trail: 25 mm       # Minaker sample
  roll_steer: -5 %               # [P10] "-8 to -3 %": the rear steers INTO the turn in
                                 # roll (outer wheel toes in in jounce) = understeer,
                                 # hence NEGATIVE here
  roll_camber: 60 %              # [P10] 50-65 %
  lateral_force_steer: -0.025 deg/kN # [P10] 0.015-0.04 as magnitude: the loaded wheel
                                     # toes IN (into the turn) = understeer, negative
  lateral_force_camber: 0.20 deg/kN  # [P10] 0.15-0.4
  aligning_torque_steer: 0.08 deg/100Nm  # [P10] 0.06-0.1; Mz toes the rear out of the
                                         # turn: always an oversteer effect (docs/physics.md 5.7)
  aligning_torque_camber: 0.03 deg/100Nm

# roll.gradient is left out so that it is derived from the per-axle roll stiffnesses:
#   Kp = m h1 / (Kphi_f + Kphi_r - m g h1) = 3.6 deg/g here ([P10]: 3.5-3.8 deg/g),
#   h1 = 0.55 m - 0.085 m (roll axis under the CG) = 0.465 m.
# roll.stiffness_distribution_front is derived too (62.8 %); the loader refuses it
# together with front and rear roll_stiffness. The alternative, WITHOUT the two
# roll_stiffness keys above (the distribution then also sets the load transfer):
# roll:
#   gradient: 3.6 deg/g
#   stiffness_distribution_front: 62.8 %

steering:
  ratio: 15.5                    # [P75] 14.8-16 ([TSX] 14.8)
  caster_trail: 20 mm            # mechanical trail at the ground
  torsion_bar_stiffness: 1.5 N*m/deg  # [PS] ~6 N*m at ~4 deg valve angle; [P75] 1.5-2.5
  rack_c_factor: 48 mm/rev       # => steering-arm length N c/(2 pi) = 118 mm
  rack_piston_area: 804 mm^2     # 40 mm bore, 24 mm rod: pi/4 (40^2 - 24^2)
  valve_curve:                   # assist pressure vs torsion-bar torque, a typical rotary-valve shape
    torque:   [0, 1, 2, 3, 4, 5, 6]               # N*m (the default unit)
    pressure: [0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6]  # MPa (the default unit)
  kc_includes_steering_compliance: false  # the K&C steer values above were measured
                                          # with the rack held: the budget adds the
                                          # steering compliance row
  # stiffness: 416 N*m/deg      # kingpin moment per road-wheel steer, wheel held;
  #                             # overrides the value derived from the torsion bar,
  #                             # N^2 K_tb (1 + r_p A_p dP/dT) = 240.25 x 1.5 x 1.154
  #                             # = 416 N*m/deg at 0 g (and constant: no assist gain
  #                             # with ay once given)

# Front-wheel drive, open differential (docs/traction.md): the --ax analyses and the
# g-g diagram. A typical front-biased brake balance for a 62 % front-weight car.
drive:
  layout: FWD
  # Unequal half-shafts of a transverse engine with the gearbox on the left and no
  # intermediate shaft (the classic torque-steer layout; Milliken & Milliken, Race Car
  # Vehicle Dynamics, and Gillespie, Fundamentals of Vehicle Dynamics, ch. 8): the short
  # left shaft and the long right one drop the same ~30 mm from the differential to the
  # hubs at design ride height, atan(30/430) = 4.0 deg and atan(30/690) = 2.5 deg; the
  # wheel radius is the loaded radius of the 215/55 R17 (334 mm free). Under power the
  # car pulls toward the larger angle (left); docs/traction.md "Torque steer".
  driveshaft: {angle_left: 4.0 deg, angle_right: 2.5 deg, length_left: 430 mm,
               length_right: 690 mm, wheel_radius: 315 mm}
brakes:
  front_share: 70 %
