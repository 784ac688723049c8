# plugins/ipopt: the Ipopt backend of nlp::Solver (library belay::ipopt), and its run-time plugin.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Ipopt stays private: the public header does not include it.
belay_add_library(ipopt
  SOURCES
    src/options.cpp
    src/solver.cpp
  PUBLIC_DEPS belay::nlp
  PRIVATE_DEPS PkgConfig::IPOPT)

# The plugin (a MODULE library in the build tree's plugin directory), once core/plugin exists.
if(COMMAND belay_add_plugin)
  belay_add_plugin(belay_plugin_ipopt SOURCES src/plugin.cpp LIBS belay::ipopt)
  target_compile_definitions(belay_plugin_ipopt PRIVATE IPOPT_PLUGIN_VERSION="${PROJECT_VERSION}+ipopt-${IPOPT_VERSION}")
  # Installed in lib/belay/plugins, it must find libbelay_ipopt.so in lib (the application that
  # loads it does not link belay_ipopt itself).
  file(RELATIVE_PATH plugin_to_lib "/${BELAY_PLUGIN_INSTALL_DIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(belay_plugin_ipopt PROPERTIES INSTALL_RPATH "$ORIGIN/${plugin_to_lib}")
endif()
