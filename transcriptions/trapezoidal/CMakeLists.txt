# Trapezoidal collocation: the library belay::trapezoidal (class
# belay::transcriptions::Trapezoidal) and the plugin "trapezoidal" (kind "transcription").
belay_add_library(trapezoidal
  SOURCES src/trapezoidal.cpp
  PUBLIC_DEPS belay::transcription_kit)
belay_add_plugin(belay_plugin_trapezoidal SOURCES src/plugin.cpp LIBS belay::trapezoidal)
