# a valve curve freed twice: with its family and on its own
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.valve_curves: {shape: increments, min: 0 MPa, max: 4 MPa}
  steering.valve_curves[2]: {shape: convex, min: 0 MPa, max: 4 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
