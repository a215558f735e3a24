# Optimised by kcsteer optimise tests/data/splice/car-spec.yaml
# base design: tests/data/splice/car.yaml
# every target met with the least change; changed:
#   front.axle_cornering_stiffness: 53 kN/rad -> 49.1525 kN/rad (-3.84749 kN/rad)
#   rear.axle_cornering_stiffness: 53 kN/rad -> 53.7149 kN/rad (+0.714924 kN/rad)
# values written to 5 significant digits: no target moves by more than 1 % of its tolerance
# A 2-DOF car for the splice test (designs/arbitrary-oversteer.yaml in other units).
name: Splice test car   # the name stays
vehicle:
  mass: 1 t                     # as weighed
  yaw_inertia: 1.5 t*m^2
  cg_to_front_axle: 1350 mm     # a
  cg_to_rear_axle: 1.15 m       # b
front:
  axle_cornering_stiffness: 49153   # bare: N/rad
rear: {axle_cornering_stiffness: 53.715 kN/rad}   # flow style kept
