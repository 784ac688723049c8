# Installs the build tree into a scratch prefix and builds a tiny consumer
# against it, once with find_package(belay) and once with pkg-config.
# Skipped in sanitizer builds: the consumer is built without the sanitizer runtime.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize")
  return()
endif()
add_test(NAME install:consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install:consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
