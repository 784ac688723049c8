# belay bench: a problem config that does not exist.
problems:
  - {name: B1, config: good.yaml}
  - {name: B2, config: no_such_problem.yaml}
