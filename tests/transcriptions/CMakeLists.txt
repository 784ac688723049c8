# Tests of the explicit integrators (integrators/) and of multiple shooting (transcriptions/).
belay_add_test(test_transcriptions
  SOURCES
    test_integrators.cpp
    test_multiple_shooting.cpp
    test_transcription_plugins.cpp
  LIBS belay::integrators belay::multiple_shooting belay::plugin)
if(TARGET test_transcriptions)
  add_dependencies(test_transcriptions belay_plugin_euler belay_plugin_rk4 belay_plugin_multiple_shooting)
  target_compile_definitions(test_transcriptions PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}")
endif()

# Solving the benchmark problems B1 and B3 with Ipopt, when the Ipopt backend is built.
if(TARGET belay::ipopt)
  belay_add_test(test_transcriptions_ipopt
    SOURCES test_solve_benchmarks.cpp
    LIBS belay::integrators belay::multiple_shooting belay::ipopt)
endif()
