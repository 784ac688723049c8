# plugins/nlopt: the NLopt backend of nlp::Solver (library belay::nlopt), and its run-time plugin.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

# NLopt stays private: the public header does not include it.
belay_add_library(nlopt
  SOURCES
    src/options.cpp
    src/solver.cpp
  PUBLIC_DEPS belay::nlp
  PRIVATE_DEPS PkgConfig::NLOPT)

if(COMMAND belay_add_plugin)
  belay_add_plugin(belay_plugin_nlopt SOURCES src/plugin.cpp LIBS belay::nlopt)
  target_compile_definitions(belay_plugin_nlopt PRIVATE NLOPT_PLUGIN_VERSION="${PROJECT_VERSION}+nlopt-${NLOPT_VERSION}")
  # Installed in lib/belay/plugins, it must find libbelay_nlopt.so in lib.
  file(RELATIVE_PATH plugin_to_lib "/${BELAY_PLUGIN_INSTALL_DIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(belay_plugin_nlopt PROPERTIES INSTALL_RPATH "$ORIGIN/${plugin_to_lib}")
endif()
