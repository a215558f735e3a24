# kcsteer design: the bundled mid-size front-drive sedan (designs/sedan.yaml) described the
# way a K&C rig and a component supplier would: springs and anti-roll bars instead of axle
# roll stiffness, tabulated (nonlinear) roll steer and lateral-force steer, a saturating
# Magic-Formula tyre for the limit, a speed-sensitive power-steering valve family, and the
# steering-system compliances and frictions. Plausible values, not a measured vehicle;
# sources as in sedan.yaml ([P..] = docs/physics.md section, [PS] = typical power-steering values).
name: Mid-size FWD sedan, nonlinear K&C and speed-sensitive steering
vehicle:
  mass: 1600 kg
  yaw_inertia: 2650 kg*m^2
  cg_to_front_axle: 1.050 m
  wheelbase: 2.775 m
  cg_height: 0.55 m
front:                            # MacPherson strut
  track: 1.580 m
  roll_centre_height: 70 mm
  spring_rate: 30 N/mm            # corner spring; 590 N*m/deg of roll with the motion ratio
  spring_motion_ratio: 0.95       # strut: spring almost at the wheel
  anti_roll_bar: {diameter: 20 mm, length: 800 mm, lever_arm: 180 mm, motion_ratio: 0.6}
  tyre:                           # 215/55 R17
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
    camber_stiffness: 0.012 1/deg
    pneumatic_trail: 28 mm
    parking_torque: 200 N*m       # scrub torque at standstill: (2/3) mu Fz a, mu 0.8, a 0.08 m
    magic_formula: {peak_friction: 1.05, friction_load_sensitivity: -0.12,
                    nominal_load: 4500 N, shape: 1.35, curvature: 0.0}
  roll_steer:                     # progressive: 4 % near centre, 5 % at 5 deg of roll
    roll:  [0, 1, 2, 3, 4, 5]                     # deg
    steer: [0, 0.040, 0.085, 0.135, 0.190, 0.250] # deg, out of the turn
  roll_camber: 85 %
  lateral_force_steer:            # per wheel; the bushing softens with load
    force: [0, 1000, 2000, 3000, 4000, 5000]      # N
    steer: [0, 0.030, 0.062, 0.097, 0.135, 0.177] # deg
  lateral_force_camber: 0.25 deg/kN
  aligning_torque_steer: 0.25 deg/100Nm
  aligning_torque_camber: 0.05 deg/100Nm
rear:                             # multilink
  track: 1.570 m
  roll_centre_height: 110 mm
  spring_rate: 25 N/mm
  spring_motion_ratio: 0.75
  anti_roll_bar: {diameter: 20 mm, inner_diameter: 16 mm, length: 900 mm, lever_arm: 200 mm,
                  motion_ratio: 0.8}
  tyre:
    cornering_stiffness: {c1: 0.28 1/deg, c2: -1.2e-5 1/(deg*N)}
    camber_stiffness: 45 N/deg
    pneumatic_trail: 25 mm
    magic_formula: {peak_friction: 1.05, friction_load_sensitivity: -0.12,
                    nominal_load: 4500 N, shape: 1.35, curvature: 0.0}
  roll_steer:                     # into the turn (negative): roll understeer at the rear
    roll:  [0, 1, 2, 3, 4, 5]
    steer: [0, -0.050, -0.100, -0.155, -0.215, -0.280]
  roll_camber: 60 %
  lateral_force_steer: -0.025 deg/kN
  lateral_force_camber: 0.20 deg/kN
  aligning_torque_steer: 0.08 deg/100Nm
  aligning_torque_camber: 0.03 deg/100Nm
steering:
  steering_arm: 118.4 mm          # with the c-factor: ratio 15.5
  rack_c_factor: 48 mm/rev
  caster_trail: 20 mm
  kingpin_inclination: 13 deg     # MacPherson: 12-15 deg
  kingpin_offset: 15 mm           # scrub radius at the ground
  torsion_bar_stiffness: 1.5 N*m/deg
  column_stiffness: 60 N*m/deg    # column and intermediate shaft
  gear_stiffness: 150 N*m/deg     # rack, housing mounts and tie rods, at the pinion
  column_friction: 0.4 N*m
  rack_friction: 150 N
  rack_piston_area: 804 mm^2
  relief_pressure: 9.5 MPa
  lock: 38 deg
  valve_curves:                   # speed-sensitive assist: more at parking, less at speed
    - {speed: 0 km/h,   torque: [0, 1, 2, 3, 4, 5, 6], pressure: [0, 0.08, 0.45, 1.5, 3.6, 6.8, 9.0]}
    - {speed: 60 km/h,  torque: [0, 1, 2, 3, 4, 5, 6], pressure: [0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6]}
    - {speed: 120 km/h, torque: [0, 1, 2, 3, 4, 5, 6], pressure: [0, 0.03, 0.18, 0.6, 1.6, 3.6, 6.5]}
  kc_includes_steering_compliance: false

# Front-wheel drive and a front-biased brake balance, as designs/sedan.yaml: the --ax
# analyses and the g-g diagram, whose pure-ay points are this design's sweep limit.
drive:
  layout: FWD
brakes:
  front_share: 70 %
