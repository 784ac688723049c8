belay_add_test(test_config SOURCES test_config.cpp test_config_limits.cpp LIBS belay::config)
if(TARGET test_config)
  target_compile_definitions(test_config PRIVATE BELAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
