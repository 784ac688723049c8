# B4 with n = 2 (nx = 15); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 2}}
guess:                          # not the card's: see gen_hanging_chain.py
  states: {from: [0.072597431644, 0.043301270189, -0.240518145253, 0.287402568356, 0.043301270189, -0.240518145253, 0, 0, 0, 0, 0, 0, 0.36, 0, 0]}
  controls: {value: [0, 0, 0]}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0.4, 0, 0, 0, 0, 0, 0, 0, 0, 0.6, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [0.36, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1, v2], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1, v2], weight: 10.0, at: final}
