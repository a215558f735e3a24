# a freed valve curve that the design does not have
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.valve_curves[3]: {shape: increments, min: 0 MPa, max: 4 MPa}
  steering.valve_curve: {shape: increments, min: 0 MPa, max: 4 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
