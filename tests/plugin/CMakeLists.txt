# Test plugins: directory A holds a good plugin (hello), one built against another API version
# (future), one that cannot be loaded (broken) and a library without a record (norecord);
# directory B holds a good plugin (polite) that the tests find through BELAY_PLUGIN_PATH;
# directory C holds a library of three plugins (family) and the stale ones: an API version 1
# library (legacy), plugins built against another belay version, ABI or interface version.
set(dir_a "${CMAKE_CURRENT_BINARY_DIR}/plugins_a")
set(dir_b "${CMAKE_CURRENT_BINARY_DIR}/plugins_b")
set(dir_c "${CMAKE_CURRENT_BINARY_DIR}/plugins_c")

belay_add_plugin(belay_test_hello SOURCES hello_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
belay_add_plugin(belay_test_future SOURCES future_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
target_compile_definitions(belay_test_future PRIVATE BELAY_PLUGIN_API_VERSION_OVERRIDE=1000)
belay_add_plugin(belay_test_broken SOURCES broken_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
belay_add_plugin(belay_test_polite SOURCES polite_plugin.cpp OUTPUT_DIRECTORY "${dir_b}" NO_INSTALL)
add_library(belay_test_norecord MODULE norecord.cpp)
set_target_properties(belay_test_norecord PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${dir_a}")

belay_add_plugin(belay_test_family SOURCES family_a.cpp family_b.cpp OUTPUT_DIRECTORY "${dir_c}"
                 NO_INSTALL)
belay_add_plugin(belay_test_legacy SOURCES legacy_plugin.cpp OUTPUT_DIRECTORY "${dir_c}" NO_INSTALL)
set(stale_targets)
foreach(stale old_belay:BELAY_PLUGIN_BELAY_VERSION_OVERRIDE="0.0.1"
              other_abi:BELAY_PLUGIN_ABI_TAG_OVERRIDE="othercc-1.0"
              old_interface:BELAY_TEST_STALE_INTERFACE)
  string(FIND "${stale}" ":" colon)
  string(SUBSTRING "${stale}" 0 ${colon} name)
  math(EXPR colon "${colon} + 1")
  string(SUBSTRING "${stale}" ${colon} -1 definition)
  belay_add_plugin(belay_test_stale_${name} SOURCES stale_plugin.cpp OUTPUT_DIRECTORY "${dir_c}"
                   NO_INSTALL)
  target_compile_definitions(belay_test_stale_${name} PRIVATE ${definition}
                             BELAY_TEST_STALE_NAME="${name}")
  list(APPEND stale_targets belay_test_stale_${name})
endforeach()

belay_add_test(test_plugin SOURCES test_plugin.cpp LIBS belay::plugin ${CMAKE_DL_LIBS})
if(TARGET test_plugin)
  add_dependencies(test_plugin belay_test_hello belay_test_future belay_test_broken
                   belay_test_polite belay_test_norecord belay_test_family belay_test_legacy
                   ${stale_targets})
  target_compile_definitions(test_plugin PRIVATE
    BELAY_TEST_PLUGIN_DIR_A="${dir_a}" BELAY_TEST_PLUGIN_DIR_B="${dir_b}"
    BELAY_TEST_PLUGIN_DIR_C="${dir_c}")
endif()

# scripts/check-plugin-abi: the tree's lock is current, and the script fails on an interface change
# without a version bump (on a scratch copy).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME plugin:check-plugin-abi
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_abi_test.sh ${PROJECT_SOURCE_DIR})
endif()
