# What the four rappelling scenarios share (docs/rope_biped.md §5-§6): the model, the variable
# boxes of §6.1, the initial state and guess of §6.3-§6.4 (alpha = 0.3, q_r = 0.3), the
# inverse-dynamics rows of every interval and the fixed rope anchor. Each scenario is an overlay
# of this file (`base: rope_biped.yaml`) that adds its schedule, contact terms and cost. Terms are
# named, so an overlay (or --set terms.NAME.options.KEY=VALUE) reaches one by name; NAME: null
# removes it.
model: {plugin: rope_biped}
controls:
  a: {lower: -100, upper: 100}
  F_left: {lower: -10000, upper: 10000}
  F_right: {lower: -10000, upper: 10000}
  F_rope: {lower: -10000, upper: 10000}
guess:                          # x_init at every node, a[2] = -9.8, no forces; dt = dt_guess
  states:
    from: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, 0.3,
           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  controls:
    value: [0, 0, -9.8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
            0, 0, 0, 0, 0, 0, 0, 0, 0]
terms:
  # The variable boxes of docs/rope_biped.md §6.1 at every node (as terms, so that an overlay can
  # place them elsewhere, e.g. not on node 0, which the initial state fixes).
  base_box: {plugin: bounds, options: {variables: ["q[0]", "q[1]", "q[2]"], lower: -10, upper: 10}}
  quaternion_box:
    plugin: bounds
    options: {variables: ["q[3]", "q[4]", "q[5]", "q[6]"], lower: -1, upper: 1}
  leg_box:                      # left x, y, z, right x, y, z sliders
    plugin: bounds
    options:
      variables: ["q[7]", "q[8]", "q[9]", "q[10]", "q[11]", "q[12]"]
      lower: [-0.3, -0.05, 0.40, -0.3, -0.10, 0.40]
      upper: [0.3, 0.10, 0.51, 0.3, 0.05, 0.51]
  ball_box:
    plugin: bounds
    options:
      variables: ["q[13]", "q[14]", "q[15]"]
      lower: [-1.57, -1.57, -3.1415]
      upper: [1.57, 1.57, 3.1415]
  rope_box: {plugin: bounds, options: {variables: ["q[16]"], lower: 0.3, upper: 4.0}}
  velocity_box: {plugin: bounds, options: {variables: [v], lower: -100, upper: 100}}
  initial:                      # x_0 = x_init (33 rows)
    plugin: initial_state
    options:
      values: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, 0.3,
               0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  underactuation:               # tau = 0 on the free-flyer and the ball joint (eq. 22; 9 rows)
    plugin: underactuation
  leg_torques:                  # the legs within +-1000 N (eq. 23; 6 rows)
    plugin: torque_bounds
    options:
      joints: [left_leg_x, left_leg_y, left_leg_z, right_leg_x, right_leg_y, right_leg_z]
      lower: -1000
      upper: 1000
  rope_pulls:                   # -10000 <= tau_rope <= 0 (eq. 9; 1 row)
    plugin: rope_pull_only
    options: {limit: 10000}
  anchor:                       # the rope tip stays where it is at x_init (eq. 7; 3 rows, every node)
    plugin: point_fixed
    options:
      point: anchor
      q: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, 0.3]
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4, options: {substeps: 1}}
solver: {plugin: ipopt}
