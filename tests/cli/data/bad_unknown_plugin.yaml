# The model plugin's name is misspelt.
model:
  plugin: cart_pol
horizon: {intervals: 20, time: fixed, T: 2.0}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
