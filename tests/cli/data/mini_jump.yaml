# A short rappelling jump (examples/rappelling/jump.yaml on 11 intervals: D 3, F 3, D 5), small
# enough for a test: it must solve, and its replay must hold.
base: ../../../examples/rappelling/jump.yaml
horizon: {intervals: 11}
schedule:
  - {action: D, intervals: 3}
  - {action: F, intervals: 3}
  - {action: D, intervals: 5}
solver: {options: {max_iter: 1000, print_level: 0}}
