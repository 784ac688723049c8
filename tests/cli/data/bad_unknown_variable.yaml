# An expression over a variable the cart-pole does not have.
model: {plugin: cart_pole}
horizon: {intervals: 20, time: fixed, T: 2.0}
terms:
  - plugin: expression
    options:
      cost: "q1^2 + speed^2"
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
