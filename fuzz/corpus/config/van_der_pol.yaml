# B2 Van der Pol oscillator; the running cost is integrated by the dynamics' own integrator.
model: {plugin: van_der_pol}
horizon: {intervals: 20, time: fixed, T: 10.0}
states:
  x1: {lower: -0.25}
controls:
  u: {lower: -1, upper: 1}
guess:
  states: {from: [0, 1]}
  controls: {value: [0]}
terms:
  - plugin: initial_state
    options: {values: [0, 1]}
  - plugin: expression
    options: {cost: "x1^2 + x2^2 + u^2", running: true, at: intervals}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4, options: {substeps: 4}}
solver: {plugin: ipopt, options: {tol: 1.0e-8}}
