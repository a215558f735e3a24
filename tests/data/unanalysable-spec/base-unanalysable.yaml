# A valid spec whose base design passes check but cannot be analysed (its rear cornering
# compliance is negative): optimise and report refuse it at the design's key.
name: unanalysable base
design: ../unanalysable/rear-compliance-negative.yaml
objective: least_change
free:
  rear.lateral_force_steer: {min: -4 deg/kN, max: -2 deg/kN}
targets:
  - {metric: K_deg_per_g, min: 0.5, max: 2.8}
