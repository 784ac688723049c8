# belay_add_plugin(<target> SOURCES ... [LIBS ...] [OUTPUT_DIRECTORY dir] [INSTALL_DESTINATION dir] [NO_INSTALL])
#
# A belay plugin library: a MODULE library lib<target>.so linking belay::plugin, with hidden symbols
# except its list of records (every BELAY_PLUGIN of its sources: one library may hold several
# plugins), built into BELAY_PLUGIN_BUILD_DIR (or OUTPUT_DIRECTORY) and installed into
# BELAY_PLUGIN_INSTALL_DIR (lib/belay/plugins, or INSTALL_DESTINATION) unless NO_INSTALL.
# Used inside belay's build and, installed next to belayConfig.cmake, by external plugin projects.
# Build it with the compiler, standard library and C++ standard belay was built with: the records
# carry an ABI tag of them, and belay refuses a plugin whose tag differs from its own.
if(NOT DEFINED BELAY_PLUGIN_INSTALL_DIR)
  include(GNUInstallDirs)
  set(BELAY_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/belay/plugins")
endif()

function(belay_add_plugin target)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(DEFINED BELAY_PLUGIN_BUILD_DIR)
      set(ARG_OUTPUT_DIRECTORY "${BELAY_PLUGIN_BUILD_DIR}")
    else()
      set(ARG_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    endif()
  endif()
  if(NOT ARG_INSTALL_DESTINATION)
    set(ARG_INSTALL_DESTINATION "${BELAY_PLUGIN_INSTALL_DIR}")
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE belay::plugin ${ARG_LIBS})
  target_compile_features(${target} PRIVATE cxx_std_20)
  if(TARGET belay_warnings)
    target_link_libraries(${target} PRIVATE belay_warnings)
  endif()
  set_target_properties(${target} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../..")  # lib/belay/plugins -> lib
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${ARG_INSTALL_DESTINATION}")
  endif()
endfunction()
