# A 2-DOF car for the splice test (designs/arbitrary-oversteer.yaml in other units).
name: Splice test car   # the name stays
vehicle:
  mass: 1 t                     # as weighed
  yaw_inertia: 1.5 t*m^2
  cg_to_front_axle: 1350 mm     # a
  cg_to_rear_axle: 1.15 m       # b
front:
  axle_cornering_stiffness: 53000   # bare: N/rad
rear: {axle_cornering_stiffness: 53 kN/rad}   # flow style kept
