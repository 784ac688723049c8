# A node range beyond the last node (20).
model: {plugin: cart_pole}
horizon: {intervals: 20, time: fixed, T: 2.0}
terms:
  - plugin: regularization
    options: {variables: [u], at: [5, 30]}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
