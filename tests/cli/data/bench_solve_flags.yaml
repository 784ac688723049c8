# belay bench: belay solve's own flags for every run (solve: section).
solve: {jit: true, threads: 2}
problems:
  - {name: B1, config: good.yaml}
