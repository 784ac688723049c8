# belay bench: one run (B4 with n = 8: more than 10 s) under a 0.5 s limit, reported "timeout".
time_limit: 0.5
problems:
  - {name: chain, config: ../../../benchmarks/problems/hanging_chain_n8.yaml}
