# The NLopt backend: analytic NLPs through the library, then the plugin through the registry and
# B2 (Van der Pol) from its configs, SLSQP against Ipopt.
belay_add_test(test_nlopt SOURCES test_solve.cpp LIBS belay::nlopt)
target_include_directories(test_nlopt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nlp)

if(TARGET belay_plugin_nlopt AND TARGET belay::run)
  belay_add_test(test_nlopt_plugin SOURCES test_plugin.cpp LIBS belay::run belay::plugin)
  target_include_directories(test_nlopt_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nlp)
  target_compile_definitions(test_nlopt_plugin PRIVATE
    BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}" BELAY_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_nlopt_plugin belay_plugin_nlopt belay_plugin_ipopt
                   belay_plugin_classic_models belay_plugin_generic_terms
                   belay_plugin_multiple_shooting belay_plugin_integrators)
endif()
