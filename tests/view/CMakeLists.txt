# belay view (apps/belay/view): the page's data in C++ (test_view: visual poses against rbd's
# forward kinematics, wall, forces, bad input), the command's exit codes, and the page itself in
# headless Chromium (browser_test.cjs; skipped with a message, exit 77, when node, Chromium or the
# npm packages are missing, a failure instead when BELAY_REQUIRE_BROWSER_TESTS=1 as in CI).
if(NOT TARGET belay_view_scene)
  return()
endif()
set(view_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
belay_add_test(test_view SOURCES test_view.cpp LIBS belay_view_scene belay::rope_biped)
if(TARGET test_view)
  target_compile_definitions(test_view PRIVATE BELAY_VIEW_TEST_DATA="${view_data}"
                             BELAY_CLI_DATA="${PROJECT_SOURCE_DIR}/tests/cli/data")
endif()

function(belay_view_cli_test name expect)
  cmake_parse_arguments(ARG "" "" "ARGS;MATCH" ${ARGN})
  add_test(NAME view:${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:belay> "-DARGS=${ARG_ARGS}" -DEXPECT=${expect}
            "-DREGEX=${ARG_MATCH}" -DWORKDIR=${view_data}
            -P ${PROJECT_SOURCE_DIR}/tests/cli/run_cli.cmake)
  set_tests_properties(view:${name} PROPERTIES TIMEOUT 120)
endfunction()
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${out})
belay_view_cli_test(missing-file 2 ARGS view no_such_result.json
  MATCH "invalid input: no_such_result.json: cannot open the result file")
belay_view_cli_test(corrupt 2 ARGS view corrupt.json MATCH "invalid input: corrupt.json: not JSON")
belay_view_cli_test(not-a-result 2 ARGS view not_a_result.json
  MATCH "not_a_result.json: not a belay result")
belay_view_cli_test(directory 2 ARGS view . MATCH "is a directory")
belay_view_cli_test(bad-urdf 2 ARGS view mini_jump.json --urdf no_such.urdf
  MATCH "no_such.urdf: cannot open the URDF file")
belay_view_cli_test(urdf-mismatch 2 ARGS view mini_jump.json
  --urdf ${PROJECT_SOURCE_DIR}/tests/cli/data/pendulum.urdf MATCH "the states have q\\[9\\] and more")
belay_view_cli_test(no-result 2 ARGS view MATCH "result is required")
if(BELAY_VIEW_BUNDLED)
  belay_view_cli_test(plots-only 0 ARGS view cart_pole.json -o ${out}/cart_pole.html
    MATCH "no 3D view \\(model 'cart_pole' has no URDF\\)" "written to .*cart_pole.html")
  belay_view_cli_test(rope-biped 0 ARGS view mini_jump.json -o ${out}/mini_jump.html
    MATCH "3D view of 7 visuals from rope_biped.urdf \\(bundled\\)")
endif()
# Without the assets the command says why, exit 1.
belay_view_cli_test(no-assets 1 ARGS view mini_jump.json -o ${out}/never.html
  MATCH "view cannot write a page" "belay_view.js" "/no/such/assets")
set_property(TEST view:no-assets PROPERTY ENVIRONMENT "BELAY_VIEW_DIR=/no/such/assets")

find_program(BELAY_TEST_NODE node)
foreach(case scene:mini_jump plots:cart_pole)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 mode)
  list(GET parts 1 result)
  if(BELAY_VIEW_BUNDLED AND BELAY_TEST_NODE)
    add_test(NAME view:browser-${mode}
      COMMAND ${BELAY_TEST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.cjs
              --belay $<TARGET_FILE:belay> --result ${view_data}/${result}.json
              --node-modules ${BELAY_VIEW_NODE_MODULES} --work ${out}/browser --mode ${mode})
  else()
    add_test(NAME view:browser-${mode} COMMAND sh -c
      "echo 'skipped: belay view was built without its JavaScript: ${BELAY_VIEW_NOTE}'; [ \"$BELAY_REQUIRE_BROWSER_TESTS\" = 1 ] && exit 1; exit 77")
  endif()
  set_tests_properties(view:browser-${mode} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endforeach()
