# B1 with N = 50.
base: cart_pole.yaml
horizon: {intervals: 50}
