# a warning of the tyre property file (an unknown key) is shown at the file's line
vehicle: {mass: 1500 kg, yaw_inertia: 2500 kg*m^2, cg_to_front_axle: 1.2 m, wheelbase: 2.7 m}
front:
  tyre: {property_file: ../bad-tir/warn-unknown-key.tir}
rear:
  tyre: {property_file: ../bad-tir/warn-unknown-key.tir}
roll: {gradient: 4 deg/g}
