# A rack friction of 1e20 N: a slip of the exponent (150 N was meant).
name: rack friction 1e20 N
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m}
front: {axle_cornering_stiffness: 120 kN/rad}
rear: {axle_cornering_stiffness: 110 kN/rad}
steering:
  ratio: 15.5
  rack_friction: 1e20 N
