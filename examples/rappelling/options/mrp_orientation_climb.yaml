# mrp_orientation.yaml for the climb (climb.yaml's x_init: alpha = 0.1, q_r = 2.0); list it after
# climb_improved.yaml.
base: mrp_orientation.yaml
guess:
  states:
    from: [0, 0, 0, 0, 0, 0, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.1, 0, 2.0,
           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
terms:
  initial:
    options:
      values: [0, 0, 0, 0, 0, 0, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.1, 0, 2.0,
               0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
