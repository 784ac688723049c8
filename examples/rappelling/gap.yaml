# Rappelling across a gap in the wall (paper eq. 29, docs/rope_biped.md §8.3), with the authors'
# code's weights (gamma_pu = 2000, gamma_rho = 1e5); gap_paper_weights.yaml is the paper's preset
# (2, 100).
# The wall x = 0.15 has no footing for world z in [-2.5, -1.5]: each stance foot adds
# 0 <= 0.01 (z + 1.5)(z + 2.5) <= 1e4. The cost pulls both feet 4 m down.
#
# 70 state nodes (69 intervals): 4104 variables and 4734 constraints (docs/rope_biped.md §9).
base: rope_biped.yaml
horizon: {intervals: 69, time: per_interval, dt_bounds: [0.01, 0.08], dt_guess: 0.01}
schedule:                       # 0-4 D; 2 x (R, D, L, D, F, D) of 5 nodes; 65-69 D
  - {action: D, intervals: 5}
  - {actions: [R, D, L, D, F, D], intervals: 5, repeat: 2}
  - {action: D, intervals: 4}
terms:
  rope_box: {options: {upper: 10.0}}
  left_on_wall:
    plugin: contact_surface
    options: {point: left_foot, surface: gap, gap: [-2.5, -1.5], at: "action:L,D"}
  left_no_slip: {plugin: no_slip, options: {point: left_foot, at: "action:L,D"}}
  left_cone: {plugin: friction_cone, options: {contact: left, mu: 0.5, at: "action:L,D"}}
  right_on_wall:
    plugin: contact_surface
    options: {point: right_foot, surface: gap, gap: [-2.5, -1.5], at: "action:R,D"}
  right_no_slip: {plugin: no_slip, options: {point: right_foot, at: "action:R,D"}}
  right_cone: {plugin: friction_cone, options: {contact: right, mu: 0.5, at: "action:R,D"}}
  left_flight: {plugin: no_force, options: {contact: left, at: "action:R,F"}}
  right_flight: {plugin: no_force, options: {contact: right, at: "action:L,F"}}
  velocity:                     # gamma_v |v|^2
    plugin: tracking
    options: {variables: [v], reference: 0, weight: 0.1}
  base_x:                       # gamma_pu (x - x_ref)^2
    plugin: tracking
    options: {variables: ["q[0]"], reference: -0.3, weight: 2000}
  orientation:                  # gamma_rho |rho - (0, 0, 0, 1)|^2
    plugin: tracking
    options: {variables: ["q[3]", "q[4]", "q[5]", "q[6]"], reference: [0, 0, 0, 1], weight: 1e5}
  feet_down:                    # gamma_pc: both feet 4 m below their start (world z)
    plugin: expression
    options:
      cost: "(left_foot_position[2] + 4)^2 + (right_foot_position[2] + 4)^2"
      weight: 1000
solver:
  plugin: ipopt
  options: {max_iter: 2000, nlp_scaling_method: gradient-based}
