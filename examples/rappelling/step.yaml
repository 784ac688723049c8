# Rappelling by stepping: the paper's Table III (docs/rope_biped.md §8.2), with the authors' code's
# weights (gamma_v = 0.01): they give the reported 2.90 s and the shrunk last L
# (docs/rope_biped.md §11).
# step_paper_weights.yaml is the paper's preset (gamma_v = 1), an overlay of this file.
#
# 75 state nodes (74 intervals): 4399 variables and 5044 constraints (docs/rope_biped.md §9).
base: rope_biped.yaml
horizon: {intervals: 74, time: per_interval, dt_bounds: [0.01, 0.08], dt_guess: 0.01}
schedule:                       # 0-4 D; 3 x (R, D, L, D) of 5 nodes; 65-74 D
  - {action: D, intervals: 5}
  - {actions: [R, D, L, D], intervals: 5, repeat: 3}
  - {action: D, intervals: 9}
terms:
  # A foot is in stance in D and in its own single-support action; the last node keeps the
  # kinematic rows (plane, no slip) but has no force (no cone).
  left_on_wall: {plugin: contact_surface, options: {point: left_foot, at: "action:L,D"}}
  left_no_slip: {plugin: no_slip, options: {point: left_foot, at: "action:L,D"}}
  left_cone: {plugin: friction_cone, options: {contact: left, mu: 1.0, at: "action:L,D"}}
  right_on_wall: {plugin: contact_surface, options: {point: right_foot, at: "action:R,D"}}
  right_no_slip: {plugin: no_slip, options: {point: right_foot, at: "action:R,D"}}
  right_cone: {plugin: friction_cone, options: {contact: right, mu: 1.0, at: "action:R,D"}}
  left_flight: {plugin: no_force, options: {contact: left, at: "action:R"}}
  right_flight: {plugin: no_force, options: {contact: right, at: "action:L"}}
  velocity:                     # gamma_v |v|^2
    plugin: tracking
    options: {variables: [v], reference: 0, weight: 0.01}
  base_x:                       # gamma_pu (x - x_ref)^2
    plugin: tracking
    options: {variables: ["q[0]"], reference: -0.3, weight: 1}
  orientation:                  # gamma_rho |rho - (0, 0, 0, 1)|^2
    plugin: tracking
    options: {variables: ["q[3]", "q[4]", "q[5]", "q[6]"], reference: [0, 0, 0, 1], weight: 1}
  rope_length:                  # gamma_qr (q_r - 2)^2
    plugin: tracking
    options: {variables: ["q[16]"], reference: 2.0, weight: 1}
solver:
  plugin: ipopt
  options: {max_iter: 1200, nlp_scaling_method: gradient-based}
