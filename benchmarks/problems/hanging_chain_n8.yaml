# B4 with n = 8 (nx = 51); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 8}}
guess:                          # not the card's: see gen_hanging_chain.py
  states: {from: [0.073432286643, 0.017101007166, -0.392794045491, 0.158484422088, 0.032139380484, -0.734006071086, 0.265207257806, 0.043301270189, -1.019439742733, 0.4216603449, 0.049240387651, -1.22865916044, 0.6583396551, 0.049240387651, -1.22865916044, 0.814792742194, 0.043301270189, -1.019439742733, 0.921515577912, 0.032139380484, -0.734006071086, 1.006567713357, 0.017101007166, -0.392794045491, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.08, 0, 0]}
  controls: {value: [0, 0, 0]}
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
