# Tests of core/ocp's options helpers and of the generic terms (terms/generic), and their plugins.
belay_add_test(terms_options SOURCES test_options.cpp LIBS belay::ocp)
belay_add_test(terms_generic SOURCES test_terms.cpp LIBS belay::terms belay::classic_models)
belay_add_test(terms_plugins SOURCES test_plugins.cpp LIBS belay::terms belay::plugin)
if(TARGET terms_plugins)
  add_dependencies(terms_plugins belay_plugin_generic_terms)
  target_compile_definitions(terms_plugins PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}")
endif()
