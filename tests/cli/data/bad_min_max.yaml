# Lower bound above the upper bound.
model: {plugin: cart_pole}
horizon: {intervals: 20, time: fixed, T: 2.0}
states:
  q1:
    lower: 2
    upper: -2
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
