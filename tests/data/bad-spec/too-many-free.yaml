# more than 32 free parameters: reported once, at the 33rd
name: bad spec
design: ../../../designs/sedan.yaml
free:
  vehicle.mass: {min: 1440 kg, max: 1760 kg}
  vehicle.yaw_inertia: {min: 2385 kg*m^2, max: 2915 kg*m^2}
  vehicle.cg_to_front_axle: {min: 0.945 m, max: 1.155 m}
  vehicle.cg_to_rear_axle: {min: 1.5525 m, max: 1.8975 m}
  vehicle.cg_height: {min: 0.495 m, max: 0.605 m}
  front.track: {min: 1.422 m, max: 1.738 m}
  front.roll_centre_height: {min: 0.063 m, max: 0.077 m}
  front.roll_stiffness: {min: 1215 N*m/deg, max: 1485 N*m/deg}
  front.tyre.cornering_stiffness.c1: {min: 0.252 1/deg, max: 0.308 1/deg}
  front.tyre.cornering_stiffness.c2: {min: -1.32e-05 1/(deg*N), max: -1.08e-05 1/(deg*N)}
  front.tyre.pneumatic_trail: {min: 0.0252 m, max: 0.0308 m}
  front.tyre.parking_torque: {min: 180 N*m, max: 220 N*m}
  front.roll_steer: {min: 0.036, max: 0.044}
  front.roll_camber: {min: 0.765, max: 0.935}
  front.lateral_force_steer: {min: 0.027 deg/kN, max: 0.033 deg/kN}
  front.lateral_force_camber: {min: 0.225 deg/kN, max: 0.275 deg/kN}
  front.aligning_torque_steer: {min: 0.225 deg/100Nm, max: 0.275 deg/100Nm}
  front.aligning_torque_camber: {min: 0.045 deg/100Nm, max: 0.055 deg/100Nm}
  rear.track: {min: 1.413 m, max: 1.727 m}
  rear.roll_centre_height: {min: 0.099 m, max: 0.121 m}
  rear.roll_stiffness: {min: 720 N*m/deg, max: 880 N*m/deg}
  rear.tyre.cornering_stiffness.c1: {min: 0.252 1/deg, max: 0.308 1/deg}
  rear.tyre.cornering_stiffness.c2: {min: -1.32e-05 1/(deg*N), max: -1.08e-05 1/(deg*N)}
  rear.tyre.camber_stiffness: {min: 2320.48 N/rad, max: 2836.14 N/rad}
  rear.tyre.pneumatic_trail: {min: 0.0225 m, max: 0.0275 m}
  rear.roll_steer: {min: -0.055, max: -0.045}
  rear.roll_camber: {min: 0.54, max: 0.66}
  rear.lateral_force_steer: {min: -0.0275 deg/kN, max: -0.0225 deg/kN}
  rear.lateral_force_camber: {min: 0.18 deg/kN, max: 0.22 deg/kN}
  rear.aligning_torque_steer: {min: 0.072 deg/100Nm, max: 0.088 deg/100Nm}
  rear.aligning_torque_camber: {min: 0.027 deg/100Nm, max: 0.033 deg/100Nm}
  steering.ratio: {min: 13.95, max: 17.05}
  steering.caster_trail: {min: 0.018 m, max: 0.022 m}
targets:
  - {metric: K_deg_per_g, value: 3.0, tolerance: 0.1}
