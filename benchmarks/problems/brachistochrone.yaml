# B3 Brachistochrone, free final time; known optimum T* = 1.8016 s.
model: {plugin: brachistochrone}
horizon: {intervals: 40, time: free, T: 2.0, T_bounds: [0.5, 10.0]}
controls:
  theta: {lower: 1.7453292519943296e-4, upper: 3.1398473392783766}   # 0.01 deg .. 179.9 deg
guess:
  states: {from: [0, 10, 0], to: [10, 5, 9.9]}
  controls: {from: [0.08726646259971647], to: [1.7540558982543013]}  # 5 deg -> 100.5 deg over the nodes
terms:
  - plugin: initial_state
    options: {values: [0, 10, 0]}
  - plugin: final_state
    options: {values: {x: 10, y: 5}}
  - plugin: min_time
    options: {weight: 1.0}
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
solver: {plugin: ipopt, options: {tol: 1.0e-8}}
