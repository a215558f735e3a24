# Cornering and camber coefficients per N of load ten times too large (0.28 and 0.012
# meant), one as a {c1, c2} mapping, one bare; the warning points at the value given.
vehicle: {mass: 1600 kg, yaw_inertia: 2650 kg*m^2, cg_to_front_axle: 1.05 m, wheelbase: 2.775 m,
          cg_height: 0.55 m}
front:
  track: 1.58 m
  tyre:
    cornering_stiffness: {c1: 2.8 1/deg, c2: -1.2e-5 1/(deg*N)}
    camber_stiffness: 0.12 1/deg
rear:
  track: 1.57 m
  tyre:
    cornering_stiffness: 2.8 1/deg
    camber_stiffness: 4500 N/deg
