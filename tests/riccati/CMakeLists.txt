# belay's interior-point solver (plugins/riccati): options, refusals, and B1-B4 solved side by side
# with Ipopt from their configs (same status, objective, solution; iterations within 20 %).
belay_add_test(test_riccati_ipm SOURCES test_interior_point.cpp
  LIBS belay::riccati belay::ipopt belay::run belay::plugin)
plugin_config_test(test_riccati_ipm PLUGINS belay_plugin_multiple_shooting
  belay_plugin_direct_collocation belay_plugin_integrators belay_plugin_classic_models
  belay_plugin_generic_terms belay_plugin_riccati)
# Its own executable: it replaces global operator new and malloc with counting ones (not in a
# sanitizer build, as tests/stageqp's test_stageqp_alloc).
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  belay_add_test(test_riccati_alloc SOURCES test_ipm_alloc.cpp
    LIBS belay::riccati belay::run belay::plugin)
  plugin_config_test(test_riccati_alloc PLUGINS belay_plugin_multiple_shooting
    belay_plugin_integrators belay_plugin_classic_models belay_plugin_generic_terms
    belay_plugin_rope_biped belay_plugin_riccati)
endif()
