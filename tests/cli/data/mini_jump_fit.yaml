# The short jump with examples/rappelling/options/fit_controls.yaml: the guess's controls fitted.
base: [mini_jump_improved.yaml, ../../../examples/rappelling/options/fit_controls.yaml]
