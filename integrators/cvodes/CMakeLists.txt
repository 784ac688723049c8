# integrators/cvodes: the SUNDIALS CVODES integrator (library belay::cvodes, class
# belay::integrators::Cvodes) and its run-time plugin "cvodes" (kind "integrator").
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)

# SUNDIALS stays private: the public header does not include it.
belay_add_library(cvodes
  SOURCES src/cvodes.cpp
  PUBLIC_DEPS belay::ocp
  PRIVATE_DEPS SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

belay_add_plugin(belay_plugin_cvodes SOURCES src/plugin.cpp LIBS belay::cvodes)
# Installed in lib/belay/plugins, it must find libbelay_cvodes.so in lib.
file(RELATIVE_PATH plugin_to_lib "/${BELAY_PLUGIN_INSTALL_DIR}" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(belay_plugin_cvodes PROPERTIES INSTALL_RPATH "$ORIGIN/${plugin_to_lib}")
