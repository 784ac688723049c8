# B4 with n = 16 (nx = 99); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 16}}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0.4, 0, 0, 0.6, 0, 0, 0.8, 0, 0, 1.0, 0, 0, 1.2, 0, 0, 1.4, 0, 0, 1.6, 0, 0, 1.8, 0, 0, 2.0, 0, 0, 2.2, 0, 0, 2.4, 0, 0, 2.6, 0, 0, 2.8, 0, 0, 3.0, 0, 0, 3.2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 3.4, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [2.04, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1, v2, v3, v4, v5, v6, v7, v8, v9, v10, v11, v12, v13, v14, v15, v16], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1, v2, v3, v4, v5, v6, v7, v8, v9, v10, v11, v12, v13, v14, v15, v16], weight: 10.0, at: final}
