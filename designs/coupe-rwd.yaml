# Rear-drive sports coupe: double wishbone front, multilink rear, electric steering
# (modelled as a fixed steering stiffness). A plausible composite, NOT a measured car,
# for the traction and braking analyses (docs/traction.md): under power the rear tyres
# carry the tractive force, so the coupe loosens (K falls) where the front-drive
# designs/sedan.yaml ploughs.
#
# Values from the K&C design ranges of docs/physics.md section 10 (roll steer, roll
# camber, compliance steer and camber), a 52 % front weight distribution usual for a
# front-engine rear-drive car, and 245/40 R18 tyres (cornering coefficient ~0.22 /deg at
# the static load, as the sedan's).
name: Rear-drive sports coupe (double wishbone / multilink), reference
description: >-
  Composite front-engine rear-drive coupe with a rear-biased drive and a 65 % front
  brake balance; plausible values from public K&C ranges, not a measured vehicle.

vehicle:
  mass: 1500 kg
  yaw_inertia: 2400 kg*m^2
  cg_to_front_axle: 1.296 m      # 52 % front weight
  wheelbase: 2.700 m
  cg_height: 0.48 m              # lower than a sedan

front:                           # double wishbone
  track: 1.560 m
  roll_centre_height: 50 mm
  roll_stiffness: 1300 N*m/deg
  tyre:                          # 245/40 R18, one of the pair
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
    camber_stiffness: 0.012 1/deg
    pneumatic_trail: 27 mm
  roll_steer: 3 %                # out of the turn in roll: roll understeer
  roll_camber: 70 %              # the wishbones recover some camber
  lateral_force_steer: 0.02 deg/kN
  lateral_force_camber: 0.15 deg/kN
  aligning_torque_steer: 0.2 deg/100Nm
  aligning_torque_camber: 0.03 deg/100Nm

rear:                            # multilink
  track: 1.580 m
  roll_centre_height: 100 mm
  roll_stiffness: 900 N*m/deg
  tyre:                          # same size as the front
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
    camber_stiffness: 45 N/deg
    pneumatic_trail: 25 mm
  roll_steer: -4 %               # into the turn in roll: roll understeer at the rear
  roll_camber: 60 %
  lateral_force_steer: -0.02 deg/kN  # the loaded wheel toes in: understeer
  lateral_force_camber: 0.15 deg/kN
  aligning_torque_steer: 0.07 deg/100Nm
  aligning_torque_camber: 0.02 deg/100Nm

steering:
  ratio: 14
  caster_trail: 22 mm
  stiffness: 450 N*m/deg         # kingpin moment per road-wheel steer, wheel held

drive:
  layout: RWD
brakes:
  front_share: 65 %
