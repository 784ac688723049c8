# B4 Hanging chain of n = 5 masses (nx = 6n + 3 = 33); written by gen_hanging_chain.py.
# The n sweep: hanging_chain_n1.yaml ... hanging_chain_n16.yaml are overlays of this file.
model: {plugin: hanging_chain, options: {n: 5, m: 0.1, D: 20.0, L: 0.2, g: 9.81}}
horizon: {intervals: 100, time: fixed, T: 4.0}
controls:
  u: {lower: -1, upper: 1}
guess:                          # not the card's: see gen_hanging_chain.py
  states: {from: [0.075288060217, 0.025, -0.317219417421, 0.177957709119, 0.043301270189, -0.576772973064, 0.36, 0.05, -0.730176711433, 0.542042290881, 0.043301270189, -0.576772973064, 0.644711939783, 0.025, -0.317219417421, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.72, 0, 0]}
  controls: {value: [0, 0, 0]}
terms:
  - plugin: initial_state
    options: {values: [0.2, 0, 0, 0.4, 0, 0, 0.6, 0, 0, 0.8, 0, 0, 1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.2, 0, 0]}
  - plugin: final_state
    options: {variables: [pe], values: [0.72, 0, 0]}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {variables: [v1, v2, v3, v4, v5], weight: 1.0, scale_by_dt: true, at: intervals}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}
  - plugin: regularization      # 10 |v(T)|^2
    options: {variables: [v1, v2, v3, v4, v5], weight: 10.0, at: final}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4, options: {substeps: 1}}
solver: {plugin: ipopt, options: {tol: 1.0e-8}}
