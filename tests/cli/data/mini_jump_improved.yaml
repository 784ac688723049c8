# The short jump with jump_improved.yaml's changes (examples/rappelling): plane rows at touch-down
# only, no rows at node 0 that the initial state fixes, no boxes at node 0. Without any
# regularization it converges, and its replay must hold against mini_jump.yaml's rows too.
base: [mini_jump.yaml, ../../../examples/rappelling/options/free_initial_bounds.yaml]
terms:
  anchor: {options: {at: [1, -1]}}
  left_on_wall: {options: {at: "action:D:no_final:first:no_initial"}}
  right_on_wall: {options: {at: "action:D:no_final:first:no_initial"}}
  left_no_slip: {options: {at: "action:D:no_final:no_initial"}}
  right_no_slip: {options: {at: "action:D:no_final:no_initial"}}
# Tighter than the paper's 1e-3: it converges there too. (The rows are then within about 5e-6 at
# the returned point: Ipopt relaxes variable bounds by 1e-8 relative and projects its last
# iterate back onto them, and a projected a = 100 moves a torque row by 100e-8 times the inertia.)
solver: {options: {tol: 1.0e-6, constr_viol_tol: 1.0e-6}}
