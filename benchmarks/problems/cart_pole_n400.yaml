# B1 with N = 400.
base: cart_pole.yaml
horizon: {intervals: 400}
