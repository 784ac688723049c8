# Jumping with the authors' code's weights (gamma_pu = gamma_rho = 10; spec §4.1, §6 item 4).
# With them the solution keeps four full flights (spec §8), unlike the paper's Fig. 3.
base: jump.yaml
terms:
  base_x: {options: {weight: 10}}
  orientation: {options: {weight: 10}}
