# A small cart-pole (B1 with N = 20): 21 nodes x 4 states + 20 intervals x 1 control = 104 variables.
model: {plugin: cart_pole}
horizon: {intervals: 20, time: fixed, T: 2.0}
states:
  q1: {lower: -2, upper: 2}
controls:
  u: {lower: -20, upper: 20}
guess:
  states: {from: [0, 0, 0, 0], to: [1, 3.141592653589793, 0, 0]}
terms:
  - plugin: initial_state
    options: {values: [0, 0, 0, 0]}
  - plugin: final_state
    options: {values: [1, 3.141592653589793, 0, 0]}
  - plugin: regularization
    options: {variables: [u], weight: 1.0, scale_by_dt: true, at: intervals}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
solver: {plugin: ipopt, options: {tol: 1.0e-8, print_level: 0}}
