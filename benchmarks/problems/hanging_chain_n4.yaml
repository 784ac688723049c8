# B4 with n = 4 (nx = 27); written by gen_hanging_chain.py.
base: hanging_chain.yaml
model: {options: {n: 4}}
guess:                          # not the card's: see gen_hanging_chain.py
  states: {from: [0.073322209792, 0.029389262615, -0.292081230948, 0.187686800762, 0.047552825815, -0.519868627169, 0.412313199238, 0.047552825815, -0.519868627169, 0.526677790208, 0.029389262615, -0.292081230948, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.6, 0, 0]}
  controls: {value: [0, 0, 0]}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0.4, 0, 0, 0.6, 0, 0, 0.8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.0, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [0.6, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1, v2, v3, v4], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1, v2, v3, v4], weight: 10.0, at: final}
