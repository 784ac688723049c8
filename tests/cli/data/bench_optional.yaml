# belay bench: an optional entry whose plugin is not installed is left out, with a note.
problems:
  - {name: B1, config: good.yaml, sizes: {name: N, key: horizon.intervals, values: [10, 20]}}
solvers:
  - {name: ipopt, plugin: ipopt}
  - {name: other, plugin: no_such_solver, optional: true}
