# belay bench: a solver plugin that does not exist (a close name is suggested).
problems:
  - {name: B1, config: good.yaml}
solvers:
  - {plugin: ipot}
