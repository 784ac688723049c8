# Rappelling by jumping: the paper's Table II (docs/rope_biped.md §8.1), with the paper's weights
# (gamma_pu = gamma_rho = 100: they reproduce the reported 1.74 s and the collapsed fourth jump,
# docs/rope_biped.md §11). jump_code_weights.yaml is the authors' code's preset, an overlay of
# this file.
#
# 100 state nodes (99 intervals) x_k = [q (17), v (16)], u_k = [a (16), F_left, F_right, F_rope
# (3 each), dt]: 5874 variables and 6486 constraints (docs/rope_biped.md §9).
base: rope_biped.yaml
horizon: {intervals: 99, time: per_interval, dt_bounds: [0.01, 0.03], dt_guess: 0.01}
schedule:                       # nodes 0-9 D, 10-19 F, ..., 70-79 F, 80-98 D; node 99 none
  - {actions: [D, F], intervals: 10, repeat: 4}
  - {action: D, intervals: 19}
terms:
  # Stance (plane 1 + no slip 3 + cone 5 rows per foot and node) in D, flight (F = 0) in F.
  left_on_wall: {plugin: contact_surface, options: {point: left_foot, at: "action:D:no_final"}}
  left_no_slip: {plugin: no_slip, options: {point: left_foot, at: "action:D:no_final"}}
  left_cone: {plugin: friction_cone, options: {contact: left, mu: 1.0, at: "action:D:no_final"}}
  right_on_wall: {plugin: contact_surface, options: {point: right_foot, at: "action:D:no_final"}}
  right_no_slip: {plugin: no_slip, options: {point: right_foot, at: "action:D:no_final"}}
  right_cone: {plugin: friction_cone, options: {contact: right, mu: 1.0, at: "action:D:no_final"}}
  left_flight: {plugin: no_force, options: {contact: left, at: "action:F"}}
  right_flight: {plugin: no_force, options: {contact: right, at: "action:F"}}
  # Cost, summed over all nodes (docs/rope_biped.md §6.2).
  velocity:                     # gamma_v |v|^2
    plugin: tracking
    options: {variables: [v], reference: 0, weight: 1}
  base_x:                       # gamma_pu (x - x_ref)^2
    plugin: tracking
    options: {variables: ["q[0]"], reference: -0.6, weight: 100}
  orientation:                  # gamma_rho |rho - (0, 0, 0, 1)|^2
    plugin: tracking
    options: {variables: ["q[3]", "q[4]", "q[5]", "q[6]"], reference: [0, 0, 0, 1], weight: 100}
  rope_length:                  # gamma_qr (q_r - 3)^2
    plugin: tracking
    options: {variables: ["q[16]"], reference: 3.0, weight: 10}
solver:
  plugin: ipopt
  options: {tol: 1.0e-3, constr_viol_tol: 1.0e-3, max_iter: 4000}
