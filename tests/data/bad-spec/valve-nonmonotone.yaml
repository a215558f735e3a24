# valve curve bounds that allow a falling curve (a negative increment)
name: bad spec
design: ../../../designs/sedan.yaml
free:
  steering.valve_curve: {shape: increments, min: -0.5 bar, max: 20 bar}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
