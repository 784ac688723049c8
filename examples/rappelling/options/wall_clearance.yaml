# The body centre and the feet stay on the robot's side of the wall plane x = 0.15 at every node
# (the paper formulation lets the body pass through it, docs/rope_biped.md §11).
terms:
  body_clearance:
    plugin: expression
    options: {constraint: "base_position[0] <= 0.15", family: wall_clearance}
  left_clearance:
    plugin: expression
    options: {constraint: "left_foot_position[0] <= 0.15", family: wall_clearance}
  right_clearance:
    plugin: expression
    options: {constraint: "right_foot_position[0] <= 0.15", family: wall_clearance}
