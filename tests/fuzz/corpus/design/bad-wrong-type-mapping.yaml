# Rule: a mapping key given a scalar
vehicle: 1500 kg
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
