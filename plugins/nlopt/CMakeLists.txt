# plugins/nlopt: the NLopt backend of nlp::Solver (library belay::nlopt), and its run-time plugin.
include(${CMAKE_CURRENT_SOURCE_DIR}/../BelayNlpBackend.cmake)
belay_add_nlp_backend(nlopt PACKAGE nlopt SOURCES src/options.cpp src/solver.cpp)
