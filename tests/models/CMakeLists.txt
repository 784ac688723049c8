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
    BELAY_TEST_MINI_JUMP_IMPROVED="${PROJECT_SOURCE_DIR}/tests/cli/data/mini_jump_improved.yaml")
endif()
