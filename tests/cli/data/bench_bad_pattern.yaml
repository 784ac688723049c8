# belay bench: an exclude pattern naming a transcription the sweep does not have.
problems:
  - {name: B1, config: good.yaml}
transcriptions:
  - {name: ms, plugin: multiple_shooting}
exclude:
  - {problem: B1, transcription: hermite}
