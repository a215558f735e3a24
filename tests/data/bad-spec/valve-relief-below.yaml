# a free relief pressure whose bounds allow it below a knot of the valve curves
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.relief_pressure: {min: 60 bar, max: 120 bar}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
