# mini_jump_improved.yaml with the base orientation as r[0..2] (orientation: mrp, through
# examples/rappelling/options/mrp_orientation.yaml): the same physical problem in other
# coordinates, so the same optimum.
base: [mini_jump_improved.yaml, ../../../examples/rappelling/options/mrp_orientation.yaml]
