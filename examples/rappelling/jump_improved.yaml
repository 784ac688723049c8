# The jump of jump.yaml (the paper's Table II, its weights) without the rows that make its NLP
# degenerate; it converges (docs/rappelling.md, "What makes it converge"). The motion, the cost
# and every other row are jump.yaml's.
#
# - Stance rows without the near-dependency. jump.yaml holds a stance foot on the wall plane AND
#   gives it zero velocity at every stance node. The integrator moves the foot between nodes by
#   dt v + O(dt^2), so the plane rows at nodes k and k+1 and the velocity rows there are linearly
#   dependent up to O(dt^2) terms: the equality Jacobian has singular values down to 1e-9, about
#   one per foot and pair of stance nodes, the multipliers of those rows are not determined, and
#   Ipopt's dual infeasibility never settles. Here the plane row holds at touch-down (the first
#   node of each stance) and the velocity rows at every stance node, as before: the foot is put
#   on the wall and then held still. Between touch-downs it may drift off the plane by O(dt^2)
#   per interval (`belay replay RESULT --against jump.yaml` measures it: 0.3 mm here).
# - No rows at node 0 that the initial state already fixes (the anchor, the feet's plane and
#   velocity: 11 rows whose Jacobian rows repeat the initial state's).
# - options/free_initial_bounds.yaml: no variable boxes at node 0, where q_r and w sit exactly on
#   their bounds (docs/rope_biped.md §11.1).
# - options/mumps_workspace.yaml: MUMPS's workspace at its estimate plus 20 %, not 1000 %: the
#   same iterates, without the page faults (performance only).
#
# 5874 variables, 6367 constraints (jump.yaml: 6486).
base: [jump.yaml, options/free_initial_bounds.yaml, options/mumps_workspace.yaml]
terms:
  anchor: {options: {at: [1, -1]}}
  left_on_wall: {options: {at: "action:D:no_final:first:no_initial"}}
  right_on_wall: {options: {at: "action:D:no_final:first:no_initial"}}
  left_no_slip: {options: {at: "action:D:no_final:no_initial"}}
  right_no_slip: {options: {at: "action:D:no_final:no_initial"}}
