belay_add_test(test_config SOURCES test_config.cpp LIBS belay::config)
