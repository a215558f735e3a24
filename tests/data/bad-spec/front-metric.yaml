# a front over a metric that is not in the targets, one over a metric two targets share,
# and too many points
name: bad spec
design: ../../../designs/sedan-nonlinear.yaml
free:
  steering.valve_curves: {shape: increments, min: 0 MPa, max: 4 MPa}
targets:
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 60 km/h, min: 22, max: 25}
  - {metric: torque_gradient_0g_Nm_per_g, at_speed: 100 km/h, min: 25, max: 28}
front: {metrics: [K_deg_per_g, torque_gradient_0g_Nm_per_g], points: 500}
