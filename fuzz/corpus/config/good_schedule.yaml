# The cart-pole with per-interval time steps over two actions of 10 intervals, one dt per action.
base: good.yaml
horizon: {intervals: 20, time: per_interval, dt_bounds: [0.05, 0.15], dt_guess: 0.1,
          dt_per_action: true}
schedule:
  - {actions: [first, second], intervals: 10}
