# Plugins built outside the belay tree, against an installed belay only (find_package and the
# installed belay_add_plugin): a model (double_integrator) and a term (control_effort), and the
# same model built stale: for plugin API version 1, and implementing an old Model interface name.
cmake_minimum_required(VERSION 3.25)
project(belay_external_plugins LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(belay REQUIRED)

belay_add_plugin(external_double_integrator SOURCES double_integrator.cpp LIBS belay::ocp
                 OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/models NO_INSTALL)
belay_add_plugin(external_control_effort SOURCES control_effort.cpp LIBS belay::ocp
                 OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/terms NO_INSTALL)

belay_add_plugin(external_double_integrator_api1 SOURCES double_integrator.cpp LIBS belay::ocp
                 OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/stale_api NO_INSTALL)
target_compile_definitions(external_double_integrator_api1 PRIVATE
                           BELAY_PLUGIN_API_VERSION_OVERRIDE=1)
belay_add_plugin(external_double_integrator_old SOURCES double_integrator.cpp LIBS belay::ocp
                 OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/stale_interface NO_INSTALL)
target_compile_definitions(external_double_integrator_old PRIVATE EXTERNAL_OLD_MODEL_INTERFACE)
