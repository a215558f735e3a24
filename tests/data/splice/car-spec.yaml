name: Splice test, Ucrit at least 216 km/h
design: car.yaml
free:
  front.axle_cornering_stiffness: {min: 30 kN/rad, max: 53 kN/rad}
  rear.axle_cornering_stiffness: {min: 50 kN/rad, max: 60 kN/rad}
targets:
  - {metric: critical_speed_mps, min: 216 km/h}
