# shape convex on a base curve that is not convex, an unknown shape, a base increment above max
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.valve_curves[0]: {shape: convex, min: 0 MPa, max: 4 MPa}
  steering.valve_curves[1]: {shape: increment, min: 0 MPa, max: 4 MPa}
  steering.valve_curves[2]: {shape: increments, min: 0 MPa, max: 2.5 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 20, max: 28}
