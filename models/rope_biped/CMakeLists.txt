# models/rope_biped: floating-base robots whose inverse dynamics enter the OCP (library
# belay::rope_biped), the rappelling paper's rope-biped (the URDF is compiled in, and installed to
# share/belay/urdf for `belay model`), and the contact terms. Plugins: models rope_biped and
# floating_base and the contact terms, in one plugin library.
set(urdf ${CMAKE_CURRENT_SOURCE_DIR}/urdf/rope_biped.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${urdf})
file(READ ${urdf} BELAY_ROPE_BIPED_URDF)
configure_file(src/rope_biped_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/rope_biped_urdf.cpp @ONLY)

belay_add_library(rope_biped
  SOURCES src/floating_base.cpp src/contact_terms.cpp ${CMAKE_CURRENT_BINARY_DIR}/rope_biped_urdf.cpp
  PUBLIC_DEPS belay::ocp belay::rbd belay::config)
install(FILES ${urdf} DESTINATION ${CMAKE_INSTALL_DATADIR}/belay/urdf)

# The plugins (models rope_biped and floating_base, the nine contact terms): one library.
belay_add_plugin(belay_plugin_rope_biped SOURCES plugins/plugins.cpp LIBS belay::rope_biped)
