# B1 with N = 25.
base: cart_pole.yaml
horizon: {intervals: 25}
