# Per-tyre cornering stiffnesses meant in N/deg but given bare, which is N/rad:
# 1080 N/rad is 18.8 N/deg. Both axles warn, front first (file order).
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front:
  tyre: {cornering_stiffness: 1080}
rear:
  tyre: {cornering_stiffness: 725}
