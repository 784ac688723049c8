# B1 Cart-pole swing-up (Kelly 2017, SIAM Review 59(4)); see docs/benchmarks.md.
# The N sweep: cart_pole_n25.yaml ... cart_pole_n800.yaml are overlays of this file.
model: {plugin: cart_pole, options: {m_cart: 1.0, m_pole: 0.3, length: 0.5, gravity: 9.81}}
horizon: {intervals: 100, time: fixed, T: 2.0}
states:
  q1: {lower: -2, upper: 2}
controls:
  u: {lower: -20, upper: 20}
guess:
  states: {from: [0, 0, 0, 0], to: [1, 3.141592653589793, 0, 0]}
  controls: {value: [0]}
terms:
  - plugin: initial_state
    options: {values: [0, 0, 0, 0]}
  - plugin: final_state
    options: {values: [1, 3.141592653589793, 0, 0]}
  - plugin: regularization       # sum_k h u_k^2
    options: {variables: [u], weight: 1.0, scale_by_dt: true, at: intervals}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4, options: {substeps: 1}}
solver: {plugin: ipopt, options: {tol: 1.0e-8}}
