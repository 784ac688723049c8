# Stepping with the paper's weights (gamma_v = 1; docs/rope_biped.md §8.2, §10 item 5).
base: step.yaml
terms:
  velocity: {options: {weight: 1}}
