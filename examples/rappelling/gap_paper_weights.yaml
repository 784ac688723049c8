# Gap crossing with the paper's weights (gamma_pu = 2, gamma_rho = 100; spec §4.3, §6 item 6).
base: gap.yaml
terms:
  base_x: {options: {weight: 2}}
  orientation: {options: {weight: 100}}
