# Direct collocation: the library belay::direct_collocation (class
# belay::transcriptions::DirectCollocation, Hermite-Simpson and Legendre-Gauss-Radau) and the
# plugin "direct_collocation" (kind "transcription").
belay_add_library(direct_collocation
  SOURCES src/direct_collocation.cpp src/radau.cpp
  PUBLIC_DEPS belay::transcription_kit)
belay_add_plugin(belay_plugin_direct_collocation SOURCES src/plugin.cpp LIBS belay::direct_collocation)
