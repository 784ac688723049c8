# Gap crossing with the paper's weights (gamma_pu = 2, gamma_rho = 100; docs/rope_biped.md §8.3,
# §10 item 6).
base: gap.yaml
terms:
  base_x: {options: {weight: 2}}
  orientation: {options: {weight: 100}}
