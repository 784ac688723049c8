# models/rope_biped: floating-base robots whose inverse dynamics enter the OCP (library
# belay::rope_biped), the rappelling paper's rope-biped (the URDF is compiled in, and installed to
# share/belay/urdf for `belay model`), and the contact terms. Plugins: models rope_biped and
# floating_base, one term plugin per contact term.
set(urdf ${CMAKE_CURRENT_SOURCE_DIR}/urdf/rope_biped.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${urdf})
file(READ ${urdf} BELAY_ROPE_BIPED_URDF)
configure_file(src/rope_biped_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/rope_biped_urdf.cpp @ONLY)

belay_add_library(rope_biped
  SOURCES src/floating_base.cpp src/contact_terms.cpp ${CMAKE_CURRENT_BINARY_DIR}/rope_biped_urdf.cpp
  PUBLIC_DEPS belay::ocp belay::rbd belay::config)
install(FILES ${urdf} DESTINATION ${CMAKE_INSTALL_DATADIR}/belay/urdf)

belay_add_plugin(belay_model_rope_biped SOURCES plugins/model.cpp LIBS belay::rope_biped)
target_compile_definitions(belay_model_rope_biped PRIVATE BELAY_MODEL_CLASS=RopeBiped
  BELAY_MODEL_NAME="rope_biped")
belay_add_plugin(belay_model_floating_base SOURCES plugins/model.cpp LIBS belay::rope_biped)
target_compile_definitions(belay_model_floating_base PRIVATE BELAY_MODEL_CLASS=FloatingBase
  BELAY_MODEL_NAME="floating_base")

# One plugin per term, from one source: class and plugin name as compile definitions.
foreach(term underactuation:Underactuation torque_bounds:TorqueBounds rope_pull_only:RopePullOnly
             point_fixed:PointFixed contact_surface:ContactSurface no_slip:NoSlip
             friction_cone:FrictionCone no_force:NoForce workspace_box:WorkspaceBox)
  string(REPLACE ":" ";" parts ${term})
  list(GET parts 0 name)
  list(GET parts 1 class)
  belay_add_plugin(belay_term_${name} SOURCES plugins/term.cpp LIBS belay::rope_biped)
  target_compile_definitions(belay_term_${name} PRIVATE BELAY_TERM_CLASS=${class}
    BELAY_TERM_NAME="${name}")
endforeach()
