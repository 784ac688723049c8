# The short jump with the acceleration regularization option (examples/rappelling/options): it
# converges, and its replay must hold.
base: [mini_jump.yaml, ../../../examples/rappelling/options/acceleration_regularization.yaml]
