# Jumping with the authors' code's weights (gamma_pu = gamma_rho = 10; docs/rope_biped.md §8.1,
# §10 item 4). With them the solution keeps four full flights (docs/rope_biped.md §11), unlike the
# paper's Fig. 3.
base: jump.yaml
terms:
  base_x: {options: {weight: 10}}
  orientation: {options: {weight: 10}}
