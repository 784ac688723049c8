# The belay command line on good and bad problem configs: exit codes and messages
# that name the file, line and key.
function(belay_cli_test name expect)
  cmake_parse_arguments(ARG "" "" "ARGS;MATCH" ${ARGN})
  add_test(NAME cli:${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:belay> "-DARGS=${ARG_ARGS}" -DEXPECT=${expect}
            "-DREGEX=${ARG_MATCH}" -DWORKDIR=${CMAKE_CURRENT_SOURCE_DIR}/data
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli:${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR}")
endfunction()

belay_cli_test(check-ok 0 ARGS check good.yaml MATCH "variables +104" "continuity +80")
belay_cli_test(plugins 0 ARGS plugins --brief MATCH "cart_pole" "multiple_shooting" "rk4")
belay_cli_test(unknown-plugin 2 ARGS check bad_unknown_plugin.yaml
  MATCH "bad_unknown_plugin.yaml:3" "model.plugin" "cart_pol" "cart_pole")
belay_cli_test(yaml-syntax 2 ARGS check bad_syntax.yaml MATCH "bad_syntax.yaml:[45]:" "YAML syntax error")
belay_cli_test(unknown-key 2 ARGS check bad_unknown_key.yaml MATCH "bad_unknown_key.yaml:4" "horizon.intervalz")
belay_cli_test(vector-size 2 ARGS check bad_vector_size.yaml MATCH "bad_vector_size.yaml:9" "guess.states.from" "4 states")
belay_cli_test(min-max 2 ARGS check bad_min_max.yaml MATCH "bad_min_max.yaml:6" "states.q1")
belay_cli_test(node-range 2 ARGS check bad_node_range.yaml MATCH "bad_node_range.yaml" "terms\\[0\\]" "outside the horizon")
belay_cli_test(unknown-variable 2 ARGS check bad_unknown_variable.yaml
  MATCH "bad_unknown_variable.yaml:7" "terms\\[0\\].options" "speed")
belay_cli_test(override 2 ARGS check good.yaml --set horizon.intervals=0 MATCH "--set horizon.intervals=0" "horizon.intervals")
belay_cli_test(missing-file 2 ARGS check no_such_file.yaml MATCH "no_such_file.yaml")
