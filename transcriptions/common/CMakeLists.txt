# transcriptions/common: the transcription kit (belay::transcription_kit), what every node-based
# transcription shares: layout, variables, terms, boxes, guesses, stages, trajectories.
belay_add_library(transcription_kit
  SOURCES src/kit.cpp
  PUBLIC_DEPS belay::ocp)
