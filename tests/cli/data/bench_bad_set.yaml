# belay bench: a problem assignment to a key the problem config does not have; the error is
# found when the run's problem is built, and reported here, not at "--set".
problems:
  - name: B1
    config: good.yaml
    set: {horizon.intervalz: 10}
