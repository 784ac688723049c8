# A YAML syntax error on line 4.
model: {plugin: cart_pole}
horizon:
  intervals: [20
transcription: {plugin: multiple_shooting}
