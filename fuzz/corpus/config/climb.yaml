# Climbing by shortening the rope (docs/rope_biped.md §8.4; the paper shows it in its video only,
# so there is one weight preset, the authors' code's). Starts with alpha = 0.1 and q_r = 2.0, rope
# goal 0.3.
#
# 95 state nodes (94 intervals): 5579 variables and 6384 constraints (docs/rope_biped.md §9).
base: rope_biped.yaml
horizon: {intervals: 94, time: per_interval, dt_bounds: [0.01, 0.08], dt_guess: 0.01}
schedule:                       # 0-4 D; 4 x (R, D, L, D) of 5 nodes; 85-94 D
  - {action: D, intervals: 5}
  - {actions: [R, D, L, D], intervals: 5, repeat: 4}
  - {action: D, intervals: 9}
guess:
  states:
    from: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.1, 0, 2.0,
           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
terms:
  leg_box: {options: {upper: [0.3, 0.10, 0.60, 0.3, 0.05, 0.60]}}
  initial:
    options:
      values: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.1, 0, 2.0,
               0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  anchor:
    options:
      q: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.1, 0, 2.0]
  left_on_wall: {plugin: contact_surface, options: {point: left_foot, at: "action:L,D"}}
  left_no_slip: {plugin: no_slip, options: {point: left_foot, at: "action:L,D"}}
  left_cone: {plugin: friction_cone, options: {contact: left, mu: 0.5, at: "action:L,D"}}
  right_on_wall: {plugin: contact_surface, options: {point: right_foot, at: "action:R,D"}}
  right_no_slip: {plugin: no_slip, options: {point: right_foot, at: "action:R,D"}}
  right_cone: {plugin: friction_cone, options: {contact: right, mu: 0.5, at: "action:R,D"}}
  left_flight: {plugin: no_force, options: {contact: left, at: "action:R"}}
  right_flight: {plugin: no_force, options: {contact: right, at: "action:L"}}
  roll_pitch_rate:              # 1000 (omega_x^2 + omega_y^2), local base angular velocity
    plugin: tracking
    options: {variables: ["v[3]", "v[4]"], reference: 0, weight: 1000}
  base_x:
    plugin: tracking
    options: {variables: ["q[0]"], reference: -0.3, weight: 1e4}
  orientation:
    plugin: tracking
    options: {variables: ["q[3]", "q[4]", "q[5]", "q[6]"], reference: [0, 0, 0, 1], weight: 1e5}
  rope_length:                  # shorten the rope to 0.3 m
    plugin: tracking
    options: {variables: ["q[16]"], reference: 0.3, weight: 1e4}
solver:
  plugin: ipopt
  options: {max_iter: 4000, nlp_scaling_method: gradient-based}
