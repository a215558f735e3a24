# at_ax under power and braking on a base design without drive: or brakes:
name: bad spec
design: ../../../designs/buick-1949.yaml
free:
  front.roll_steer: {min: 0 %, max: 8 %}
targets:
  - {metric: K_deg_per_g, at_ax: 0.2 g, min: 2}
  - {metric: K_deg_per_g, at_ax: -0.2 g, min: 2}
