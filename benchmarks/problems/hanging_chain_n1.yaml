# B4 with n = 1 (nx = 9); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 1}}
guess:                          # not the card's: see gen_hanging_chain.py
  states: {from: [0.12, 0.05, -0.194811353733, 0, 0, 0, 0.24, 0, 0]}
  controls: {value: [0, 0, 0]}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0, 0, 0, 0.4, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [0.24, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1], weight: 10.0, at: final}
