# belay bench: a plugin option out of range, found when the run's problem is built.
problems:
  - {name: B1, config: good.yaml}
transcriptions:
  - name: radau9
    plugin: direct_collocation
    options: {method: radau, degree: 9}
