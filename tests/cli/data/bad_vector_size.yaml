# The cart-pole has 4 states; the guess gives 3.
model: {plugin: cart_pole}
horizon: {intervals: 20, time: fixed, T: 2.0}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
guess:
  states:
    to: [1, 3.14, 0, 0]
    from: [0, 0, 0]
