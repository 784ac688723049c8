# Tests of the classic models (models/classic) and their plugins.
belay_add_test(models_classic SOURCES test_classic.cpp LIBS belay::classic_models belay::plugin)
if(TARGET models_classic)
  add_dependencies(models_classic belay_plugin_classic_models)
  target_compile_definitions(models_classic PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}")
endif()

# The rope-biped model and the contact terms (models/rope_biped).
belay_add_test(models_rope_biped SOURCES test_rope_biped.cpp
  LIBS belay::rope_biped belay::plugin belay::run)
if(TARGET models_rope_biped)
  add_dependencies(models_rope_biped belay_plugin_rope_biped belay_plugin_generic_terms
                   belay_plugin_multiple_shooting belay_plugin_integrators belay_plugin_ipopt)
  target_compile_definitions(models_rope_biped PRIVATE
    BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}"
    BELAY_TEST_URDF="${PROJECT_SOURCE_DIR}/models/rope_biped/urdf/rope_biped.urdf"
    BELAY_TEST_MINI_JUMP="${PROJECT_SOURCE_DIR}/tests/cli/data/mini_jump.yaml"
    BELAY_TEST_MINI_JUMP_REGULARIZED="${PROJECT_SOURCE_DIR}/tests/cli/data/mini_jump_regularized.yaml"
    BELAY_TEST_MINI_JUMP_IMPROVED="${PROJECT_SOURCE_DIR}/tests/cli/data/mini_jump_improved.yaml"
    BELAY_TEST_MINI_JUMP_MRP="${PROJECT_SOURCE_DIR}/tests/cli/data/mini_jump_mrp.yaml")
endif()

# The formula model (models/formula): its variables, dynamics against the C++ cart-pole, errors,
# its plugin; then, with Ipopt, the cart-pole and the Goddard rocket of examples/formula.
belay_add_test(models_formula SOURCES test_formula.cpp
  LIBS belay::formula_model belay::classic_models belay::plugin)
if(TARGET models_formula)
  add_dependencies(models_formula belay_plugin_formula_model)
  target_compile_definitions(models_formula PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}")
endif()
if(TARGET belay_plugin_ipopt)
  belay_add_test(models_formula_solve SOURCES test_formula_solve.cpp LIBS belay::run belay::plugin)
  if(TARGET models_formula_solve)
    add_dependencies(models_formula_solve belay_plugin_formula_model belay_plugin_classic_models
                     belay_plugin_generic_terms belay_plugin_multiple_shooting
                     belay_plugin_trapezoidal belay_plugin_integrators belay_plugin_ipopt)
    target_compile_definitions(models_formula_solve PRIVATE
      BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}" BELAY_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
