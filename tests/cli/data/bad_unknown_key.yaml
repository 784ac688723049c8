# A misspelt key.
model: {plugin: cart_pole}
horizon:
  intervalz: 20
  time: fixed
  T: 2.0
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
