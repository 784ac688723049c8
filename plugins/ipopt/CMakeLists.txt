# plugins/ipopt: the Ipopt backend of nlp::Solver (library belay::ipopt), and its run-time plugin.
include(${CMAKE_CURRENT_SOURCE_DIR}/../BelayNlpBackend.cmake)
belay_add_nlp_backend(ipopt PACKAGE ipopt SOURCES src/options.cpp src/solver.cpp)
