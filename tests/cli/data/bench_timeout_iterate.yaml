# belay bench: one run (B4 with n = 8: more than 10 s) whose time limit passes during its
# solve: reported "timeout" with the objective and violation of its last iterate.
time_limit: 4
problems:
  - {name: chain, config: ../../../benchmarks/problems/hanging_chain_n8.yaml}
