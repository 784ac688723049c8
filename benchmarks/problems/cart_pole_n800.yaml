# B1 with N = 800.
base: cart_pole.yaml
horizon: {intervals: 800}
