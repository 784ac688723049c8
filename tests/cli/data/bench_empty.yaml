# belay bench: rules that leave no run.
problems:
  - {name: B1, config: good.yaml}
exclude:
  - {problem: B1}
