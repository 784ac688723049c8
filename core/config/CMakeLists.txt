# core/config: YAML configs with typed, validated options and precise error locations.
# Lowest of the generic modules: core/plugin builds on its Schema and Options.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
belay_add_library(config
  SOURCES
    src/error.cpp
    src/format.cpp
    src/node.cpp
    src/options.cpp
    src/schema.cpp
    src/suggest.cpp
    src/load.cpp
    src/json.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp)
