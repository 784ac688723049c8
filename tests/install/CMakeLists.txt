# Installs the build tree into a scratch prefix and builds a tiny consumer
# against it, once with find_package(belay) and once with pkg-config; then builds plugins outside
# the tree against it (plugins/) and solves a problem with them using the installed belay.
# Skipped in sanitizer builds: the consumer is built without the sanitizer runtime.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize")
  return()
endif()
# The plugin API version, for the messages the test expects (read, not repeated here).
file(STRINGS ${PROJECT_SOURCE_DIR}/core/plugin/include/belay/plugin/plugin.hpp api_line
     REGEX "^#define BELAY_PLUGIN_API_VERSION [0-9]+$")
string(REGEX REPLACE ".* " "" plugin_api_version "${api_line}")
add_test(NAME install:consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DPLUGINS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/plugins
    -DBELAY_VERSION=${PROJECT_VERSION}
    -DBELAY_PLUGIN_API_VERSION=${plugin_api_version}
    -DWITH_IPOPT=$<TARGET_EXISTS:belay_plugin_ipopt>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install:consumer PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
