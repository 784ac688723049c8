# The stepping of step.yaml without the rows that make its NLP degenerate, as in jump_improved.yaml
# (whose header says why): each stance foot's plane row at touch-down only, its velocity rows at
# every stance node but node 0, no anchor row at node 0, and no variable boxes at node 0
# (options/free_initial_bounds.yaml); options/mumps_workspace.yaml is performance only. The motion,
# the cost and every other row are step.yaml's.
base: [step.yaml, options/free_initial_bounds.yaml, options/mumps_workspace.yaml]
terms:
  anchor: {options: {at: [1, -1]}}
  left_on_wall: {options: {at: "action:L,D:first:no_initial"}}
  right_on_wall: {options: {at: "action:R,D:first:no_initial"}}
  left_no_slip: {options: {at: "action:L,D:no_initial"}}
  right_no_slip: {options: {at: "action:R,D:no_initial"}}
