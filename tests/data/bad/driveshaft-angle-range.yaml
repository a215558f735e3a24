# Rule: a driveshaft joint angle is within -28.6 to 28.6 deg
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  cg_height: 0.5 m
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
drive:
  layout: FWD
  driveshaft: {angle_left: 3 deg, angle_right: 35 deg, length_left: 450 mm, length_right: 650 mm, wheel_radius: 310 mm}
