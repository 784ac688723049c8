# Test plugins: directory A holds a good plugin (hello), one built against another API version
# (future), one that cannot be loaded (broken) and a library without a record (norecord);
# directory B holds a good plugin (polite) that the tests find through BELAY_PLUGIN_PATH.
set(dir_a "${CMAKE_CURRENT_BINARY_DIR}/plugins_a")
set(dir_b "${CMAKE_CURRENT_BINARY_DIR}/plugins_b")

belay_add_plugin(belay_test_hello SOURCES hello_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
belay_add_plugin(belay_test_future SOURCES future_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
target_compile_definitions(belay_test_future PRIVATE BELAY_PLUGIN_API_VERSION_OVERRIDE=1000)
belay_add_plugin(belay_test_broken SOURCES broken_plugin.cpp OUTPUT_DIRECTORY "${dir_a}" NO_INSTALL)
belay_add_plugin(belay_test_polite SOURCES polite_plugin.cpp OUTPUT_DIRECTORY "${dir_b}" NO_INSTALL)
add_library(belay_test_norecord MODULE norecord.cpp)
set_target_properties(belay_test_norecord PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${dir_a}")

belay_add_test(test_plugin SOURCES test_plugin.cpp LIBS belay::plugin ${CMAKE_DL_LIBS})
if(TARGET test_plugin)
  add_dependencies(test_plugin belay_test_hello belay_test_future belay_test_broken
                   belay_test_polite belay_test_norecord)
  target_compile_definitions(test_plugin PRIVATE
    BELAY_TEST_PLUGIN_DIR_A="${dir_a}" BELAY_TEST_PLUGIN_DIR_B="${dir_b}")
endif()
