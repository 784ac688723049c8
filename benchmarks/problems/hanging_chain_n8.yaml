# B4 with n = 8 (nx = 51); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 8}}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0.4, 0, 0, 0.6, 0, 0, 0.8, 0, 0, 1.0, 0, 0, 1.2, 0, 0, 1.4, 0, 0, 1.6, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.8, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [1.08, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1, v2, v3, v4, v5, v6, v7, v8], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1, v2, v3, v4, v5, v6, v7, v8], weight: 10.0, at: final}
