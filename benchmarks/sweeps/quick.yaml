# A small sweep (6 runs of well under a second each), for the tests and to try belay bench:
#   belay bench benchmarks/sweeps/quick.yaml
time_limit: 60
problems:
  - name: B1
    config: ../problems/cart_pole.yaml
    sizes: {name: N, key: horizon.intervals, values: [10, 20]}
  - name: B3
    config: ../problems/brachistochrone.yaml
    set: {horizon.intervals: 20}
transcriptions:
  - {name: ms, plugin: multiple_shooting}
  - {name: hs, plugin: direct_collocation, options: {method: hermite_simpson},
     uses_integrator: false}
integrators:
  - {name: rk4, plugin: rk4}
solvers:
  - {name: ipopt, plugin: ipopt, options: {print_level: 3}}   # merged over the problems' tol
