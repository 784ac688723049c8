# belay bench: --threads out of its range in the solve: section.
problems:
  - {name: B1, config: good.yaml}
solve: {threads: 0}
