# Stepping with the paper's weights (gamma_v = 1; spec §4.2, §6 item 5).
base: step.yaml
terms:
  velocity: {options: {weight: 1}}
