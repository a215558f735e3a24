# kcsteer test design: a front-drive sedan whose tyres come from the synthetic property
# files in data/ (MF 6.1 front, MF 5.2 rear), with K&C gradients, for the tyre tests.
name: Sedan on Magic Formula property files
vehicle:
  mass: 1585 kg
  yaw_inertia: 2620 kg*m^2
  cg_to_front_axle: 1.065 m
  wheelbase: 2.745 m
  cg_height: 0.545 m
front:
  track: 1.565 m
  roll_centre_height: 65 mm
  tyre: {property_file: ../../../data/205-55R16-mf61.tir}
  roll_steer: 4.5 %
  roll_camber: 80 %
  lateral_force_steer: 0.11 deg/kN
  lateral_force_camber: 0.28 deg/kN
  aligning_torque_steer: 0.32 deg/100Nm
  aligning_torque_camber: 0.04 deg/100Nm
rear:
  track: 1.555 m
  roll_centre_height: 105 mm
  tyre:
    property_file: ../../../data/205-55R16-mf52.tir
  roll_steer: -1.5 %
  roll_camber: 65 %
  lateral_force_steer: -0.03 deg/kN
  lateral_force_camber: 0.21 deg/kN
  aligning_torque_steer: 0.07 deg/100Nm
  aligning_torque_camber: 0.02 deg/100Nm
roll:
  gradient: 4.2 deg/g
  stiffness_distribution_front: 62 %
steering:
  ratio: 15.8
  caster_trail: 21 mm
  torsion_bar_stiffness: 1.9 N*m/deg
