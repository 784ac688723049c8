# Multiple shooting: the library belay::multiple_shooting (class
# belay::transcriptions::MultipleShooting) and the plugin "multiple_shooting" (kind "transcription").
belay_add_library(multiple_shooting
  SOURCES src/multiple_shooting.cpp src/step_block.cpp
  PUBLIC_DEPS belay::transcription_kit)
belay_add_plugin(belay_plugin_multiple_shooting SOURCES src/plugin.cpp LIBS belay::multiple_shooting)
