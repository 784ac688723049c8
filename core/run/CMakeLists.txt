# core/run: from a problem config to plugins, problem, NLP, solve and result files.
find_package(nlohmann_json 3 REQUIRED)
belay_add_library(run
  SOURCES src/setup.cpp src/result.cpp src/replay.cpp
  PUBLIC_DEPS belay::ocp belay::plugin belay::config nlohmann_json::nlohmann_json)
