belay_add_test(test_ipopt
  SOURCES
    test_solve.cpp
    test_options.cpp
  LIBS belay::ipopt)
target_include_directories(test_ipopt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nlp)

# The run-time plugin, loaded through the registry from the build tree.
if(TARGET belay_plugin_ipopt)
  belay_add_test(test_ipopt_plugin SOURCES test_plugin.cpp LIBS belay::plugin belay::config belay::nlp)
  target_include_directories(test_ipopt_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../nlp)
  target_compile_definitions(test_ipopt_plugin PRIVATE
    IPOPT_PLUGIN_DIR="$<TARGET_FILE_DIR:belay_plugin_ipopt>")
  add_dependencies(test_ipopt_plugin belay_plugin_ipopt)
endif()
