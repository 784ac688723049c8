# Tests of the classic models (models/classic) and their plugins.
belay_add_test(models_classic SOURCES test_classic.cpp LIBS belay::classic_models belay::plugin)
if(TARGET models_classic)
  add_dependencies(models_classic belay_model_cart_pole belay_model_van_der_pol belay_model_brachistochrone
                   belay_model_hanging_chain)
  target_compile_definitions(models_classic PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}")
endif()
