# core/run: from a problem config to plugins, problem, NLP, solve and result files.
find_package(nlohmann_json 3 REQUIRED)
belay_add_library(run
  SOURCES src/setup.cpp src/result.cpp src/replay.cpp src/stop.cpp src/environment.cpp
          src/result_file.cpp src/memory.cpp src/phases.cpp src/guess_fit.cpp
  PUBLIC_DEPS belay::ocp belay::plugin belay::config nlohmann_json::nlohmann_json)
# result.json's "environment" block records the version and build type of this library.
set_source_files_properties(src/environment.cpp PROPERTIES COMPILE_DEFINITIONS
  "BELAY_VERSION_STRING=\"${PROJECT_VERSION}\";BELAY_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
