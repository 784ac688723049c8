# integrators/: one-step integrators (ocp::Integrator). The symbolic ones live in the library
# belay::integrators (headers belay/integrators/*.hpp), CVODES (numeric) in belay::cvodes
# (cvodes/); each is also a run-time plugin of kind "integrator" (one MODULE per integrator, in
# the sub-folders).
belay_add_library(integrators
  SOURCES src/explicit.cpp
  PUBLIC_DEPS belay::ocp)
add_subdirectory(euler)
add_subdirectory(rk4)
add_subdirectory(cvodes)
