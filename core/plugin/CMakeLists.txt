# core/plugin: run-time plugins through Boost.DLL (the exported record and the registry).
# Builds on core/config (option schemas, validated options).
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)

# Where plugins go: in the build tree, and under the install prefix. The registry searches both
# (the build tree only when it runs from the build tree).
set(BELAY_PLUGIN_BUILD_DIR "${PROJECT_BINARY_DIR}/lib/belay/plugins" CACHE INTERNAL "Plugin directory of the build tree")
set(BELAY_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/belay/plugins" CACHE INTERNAL "Plugin directory, relative to the install prefix")

belay_add_library(plugin
  SOURCES src/registry.cpp
  PUBLIC_DEPS belay::config Boost::headers
  PRIVATE_DEPS Boost::filesystem ${CMAKE_DL_LIBS})
# belay/plugin/version.hpp: the project version, compiled into every plugin's records.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/belay/plugin/version.hpp @ONLY)
target_include_directories(belay_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/belay/plugin/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/belay/plugin)
target_compile_definitions(belay_plugin PRIVATE
  BELAY_PLUGIN_BUILD_DIR="${BELAY_PLUGIN_BUILD_DIR}"
  BELAY_PLUGIN_BUILD_ROOT="${PROJECT_BINARY_DIR}"
  BELAY_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${BELAY_PLUGIN_INSTALL_DIR}"
  BELAY_PLUGIN_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

# belay_add_plugin(): see cmake/BelayPlugin.cmake (also installed for external plugin projects;
# belayConfig.cmake can include(${CMAKE_CURRENT_LIST_DIR}/BelayPlugin.cmake)).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/BelayPlugin.cmake)
install(FILES cmake/BelayPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/belay)

# Until plugin API version 2 every plugin had its own library; an existing build tree still holds
# those (libbelay_model_cart_pole.so, ...), which every scan would report as refused, API 1
# libraries. They are not built any more: remove them.
file(GLOB belay_stale_plugins LIST_DIRECTORIES false
     "${BELAY_PLUGIN_BUILD_DIR}/libbelay_model_*.so" "${BELAY_PLUGIN_BUILD_DIR}/libbelay_term_*.so"
     "${BELAY_PLUGIN_BUILD_DIR}/libbelay_plugin_euler.so"
     "${BELAY_PLUGIN_BUILD_DIR}/libbelay_plugin_rk4.so")
if(belay_stale_plugins)
  file(REMOVE ${belay_stale_plugins})
  message(STATUS "Removed plugin libraries of the one-library-per-plugin layout: ${belay_stale_plugins}")
endif()
