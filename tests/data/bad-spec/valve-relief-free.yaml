# a free relief pressure together with a freed valve curve whose bounds could pass it
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.relief_pressure: {min: 9.5 MPa, max: 12 MPa}
  steering.valve_curves[1]: {shape: increments, min: 0 MPa, max: 4 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
