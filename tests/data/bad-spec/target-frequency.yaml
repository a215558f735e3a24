# Rule: a frequency needs a unit (Hz or rad/s), is > 0, and only for a frequency-response
# metric; at_frequency misspelt gets a suggestion
name: bad spec
design: ../../../designs/sedan.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: yaw_rate_phase_lag_deg, at_frequency: 1, max: 40 deg}
  - {metric: yaw_rate_phase_lag_deg, at_frequency: 2 m/s, max: 40 deg}
  - {metric: yaw_rate_phase_lag_deg, at_frequency: 0 Hz, max: 40 deg}
  - {metric: K_deg_per_g, at_frequency: 1 Hz, min: 2}
  - {metric: yaw_rate_phase_lag_deg, at_freqency: 1 Hz, max: 40 deg}
  - {metric: yaw_rate_phase_lag_deg, frequency: 1 Hz, max: 40 deg}
  - {metric: yaw_rate_phase_lag_deg, at_frequency: 1 Hzz, max: 40 deg}
  - {metric: yaw_rate_phase_lag_deg, at_frequency: [1 Hz], max: 40 deg}
