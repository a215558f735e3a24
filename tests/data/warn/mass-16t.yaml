# A misplaced decimal point: 16 t for 1.6 t.
vehicle: {mass: 16 t, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front: {axle_cornering_stiffness: 120 kN/rad}
rear: {axle_cornering_stiffness: 110 kN/rad}
