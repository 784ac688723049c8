# belay bench: an unknown key in a transcription entry.
problems:
  - {name: B1, config: good.yaml}
transcriptions:
  - {name: ms, plugin: multiple_shooting, optoins: {}}
