# The reference sedan (designs/sedan.yaml) with its K&C gradients taken from rig files
# instead of typed numbers: every roll_steer, roll_camber, lateral_force_*, aligning_torque_*
# below is `{from: FILE, test: NAME, channel: NAME, window: QUANTITY}` (docs/kc-data.md), a
# least-squares line over the window around the design position, up and down strokes
# averaged, both wheels converted from the rig's toe-in / camber top-out convention to
# kcsteer's (steer out of the turn, camber to the ground leaning out) and averaged.
# Paths are relative to this file. The data in data/ are SYNTHETIC (tools/gen_kc_data.py):
# sedan.yaml's gradients plus nonlinearity, hysteresis and noise, so this design's budget is
# close to sedan.yaml's, not equal (`kcsteer compare designs/sedan.yaml
# designs/sedan-measured.yaml`; the K&C values themselves: `kcsteer kc data/sedan-kc.csv`).
# The tyres come from the Magic Formula property file data/205-55R16-mf61.tir (synthetic,
# docs/tyre-mf.md), evaluated at each axle's static wheel load; kcsteer tyre prints its
# values. Everything else is sedan.yaml's; its comments on the sources of those values apply.
name: Mid-size FWD sedan (MacPherson / multilink), K&C from rig data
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
  tyre:                          # 205/55 R16, one of the pair: cornering and camber
    property_file: ../data/205-55R16-mf61.tir  # stiffness, trail and the saturating curve
                                 # from the Magic Formula file at the static wheel load
                                 # (docs/tyre-mf.md); the file has no parking torque:
    parking_torque: 200 N*m      # scrub torque at standstill: (2/3) mu Fz a, mu 0.8, a 0.08 m
  roll_steer: {from: ../data/sedan-kc.csv, test: roll, channel: toe, window: 1 deg}
  roll_camber: {from: ../data/sedan-kc.csv, test: roll, channel: camber, window: 1 deg}
  lateral_force_steer: {from: ../data/sedan-kc-lateral-parallel.csv, test: lateral_parallel, channel: toe, window: 1 kN}
  lateral_force_camber: {from: ../data/sedan-kc-lateral-parallel.csv, test: lateral_parallel, channel: camber, window: 1 kN}
  aligning_torque_steer: {from: ../data/sedan-kc-aligning-parallel.csv, test: aligning_parallel, channel: toe, window: 100 N*m}
  aligning_torque_camber: {from: ../data/sedan-kc-aligning-parallel.csv, test: aligning_parallel, channel: camber, window: 100 N*m}

rear:                            # multilink (a twist beam would be ~-2 % roll steer,
                                 # ~90 % roll camber)
  track: 1.570 m
  roll_centre_height: 110 mm
  roll_stiffness: 800 N*m/deg    # total 2150 N*m/deg = 17x m g h1 (127 N*m/deg)
  tyre: {property_file: ../data/205-55R16-mf61.tir}  # same 205/55 R16
  roll_steer: {from: ../data/sedan-kc.csv, test: roll, channel: toe, window: 1 deg}
  roll_camber: {from: ../data/sedan-kc.csv, test: roll, channel: camber, window: 1 deg}
  lateral_force_steer: {from: ../data/sedan-kc-lateral-parallel.csv, test: lateral_parallel, channel: toe, window: 1 kN}
  lateral_force_camber: {from: ../data/sedan-kc-lateral-parallel.csv, test: lateral_parallel, channel: camber, window: 1 kN}
  aligning_torque_steer: {from: ../data/sedan-kc-aligning-parallel.csv, test: aligning_parallel, channel: toe, window: 100 N*m}
  aligning_torque_camber: {from: ../data/sedan-kc-aligning-parallel.csv, test: aligning_parallel, channel: camber, window: 100 N*m}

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

# Front-wheel drive, open differential, and a front-biased brake balance, as
# designs/sedan.yaml (without its driveshaft angles): the --ax analyses. With the property
# file the combined_slip row takes the file's combined-slip functions (docs/traction.md).
drive:
  layout: FWD
brakes:
  front_share: 70 %
