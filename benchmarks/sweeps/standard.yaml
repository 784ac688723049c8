# The standard sweep of docs/benchmarks.md: B1-B4 and the rappelling jump, by direct multiple
# shooting (RK4, and CVODES where it is built) and direct collocation (Hermite-Simpson, Radau 3),
# solved by Ipopt (and NLopt's SLSQP on the small problems, where it is built).
#
#   belay bench benchmarks/sweeps/standard.yaml -o out/bench/standard
#
# Each problem keeps its own settings (B2's 4 RK4 substeps, Ipopt tol 1e-8, the jump's budget of
# 4000 iterations): an axis entry with the problem's plugin only adds its options.
time_limit: 300                 # s per run
problems:
  - name: B1                    # cart-pole swing-up
    config: ../problems/cart_pole.yaml
    sizes: {name: N, key: horizon.intervals, values: [25, 50, 100, 200]}
  - name: B2                    # Van der Pol
    config: ../problems/van_der_pol.yaml
  - name: B3                    # brachistochrone, free final time
    config: ../problems/brachistochrone.yaml
  - name: B4                    # hanging chain of n masses; each n has its own guess
    sizes:
      name: n
      values:
        - {value: 1, config: ../problems/hanging_chain_n1.yaml}
        - {value: 2, config: ../problems/hanging_chain_n2.yaml}
        - {value: 4, config: ../problems/hanging_chain_n4.yaml}
        - {value: 8, config: ../problems/hanging_chain_n8.yaml}
  - name: jump                  # the paper's rappelling jump (examples/rappelling)
    config: ../../examples/rappelling/jump.yaml
    time_limit: 3600            # 4000 Ipopt iterations: about 10 min on an idle core
    only: {transcription: ms, integrator: rk4, solver: ipopt}
transcriptions:
  - {name: ms, plugin: multiple_shooting}
  - {name: hs, plugin: direct_collocation, options: {method: hermite_simpson},
     uses_integrator: false}
  - {name: radau3, plugin: direct_collocation, options: {method: radau, degree: 3},
     uses_integrator: false}
integrators:
  - {name: rk4, plugin: rk4}
  - {name: cvodes, plugin: cvodes, optional: true, only: {transcription: ms}}
solvers:
  - {name: ipopt, plugin: ipopt}
  - {name: slsqp, plugin: nlopt, options: {algorithm: slsqp}, optional: true,
     only: [{problem: [B2, B3]}, {problem: B1, size: [25, 50]}]}
