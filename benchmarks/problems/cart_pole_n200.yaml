# B1 with N = 200.
base: cart_pole.yaml
horizon: {intervals: 200}
