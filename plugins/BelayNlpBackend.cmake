# belay_add_nlp_backend(<name> PACKAGE <pkg-config module> SOURCES ...)
#
# One NLP backend: the library belay::<name> (PUBLIC belay::nlp; the backend's own package stays
# private, the public header does not include it) and its run-time plugin belay_plugin_<name>
# (src/plugin.cpp), which gets <NAME>_PLUGIN_VERSION = "<belay version>+<name>-<package version>".
# Installed in lib/belay/plugins, the plugin finds libbelay_<name>.so in lib (the application that
# loads it does not link the backend itself): belay_add_plugin's RPATH.
find_package(PkgConfig REQUIRED)

function(belay_add_nlp_backend name)
  cmake_parse_arguments(ARG "" "PACKAGE" "SOURCES" ${ARGN})
  string(TOUPPER ${name} upper)
  pkg_check_modules(${upper} REQUIRED IMPORTED_TARGET ${ARG_PACKAGE})
  belay_add_library(${name} SOURCES ${ARG_SOURCES} PUBLIC_DEPS belay::nlp
                    PRIVATE_DEPS PkgConfig::${upper})
  belay_add_plugin(belay_plugin_${name} SOURCES src/plugin.cpp LIBS belay::${name})
  target_compile_definitions(belay_plugin_${name} PRIVATE
    ${upper}_PLUGIN_VERSION="${PROJECT_VERSION}+${name}-${${upper}_VERSION}")
endfunction()
