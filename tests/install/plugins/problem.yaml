# Rest to rest over a unit distance in T = 1 with a mass of 2, minimising the control effort
# sum dt u^2, N = 10 intervals of piecewise-constant u. The states are integrated exactly (RK4 is
# exact for this linear system under constant u), so the optimum has a closed form: with
# w = u / mass and h = T / N it is mass^2 * 12 / (1 - h^2) = 4 * 12 / 0.99 = 48.4848...
# (the continuous optimum, u / mass = 6 - 12 t, costs mass^2 * 12 = 48).
model: {plugin: double_integrator, options: {mass: 2.0}}
horizon: {intervals: 10, time: fixed, T: 1.0}
guess:
  states: {from: [0, 0], to: [1, 0]}
terms:
  - plugin: initial_state
    options: {values: [0, 0]}
  - plugin: final_state
    options: {values: [1, 0]}
  - plugin: control_effort
    options: {weight: 1.0}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
solver: {plugin: ipopt, options: {tol: 1.0e-10, print_level: 0}}
