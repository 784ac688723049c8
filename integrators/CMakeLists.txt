# integrators/: one-step integrators (ocp::Integrator). The symbolic ones live in the library
# belay::integrators (headers belay/integrators/*.hpp), CVODES (numeric) in belay::cvodes
# (cvodes/); each is also a run-time plugin of kind "integrator": euler and rk4 in one plugin
# library (plugins/explicit.cpp), cvodes in its own (it needs SUNDIALS).
belay_add_library(integrators
  SOURCES src/explicit.cpp
  PUBLIC_DEPS belay::ocp)
belay_add_plugin(belay_plugin_integrators SOURCES plugins/explicit.cpp LIBS belay::integrators)
add_subdirectory(cvodes)
