# Tests of models/rbd. The rope-biped URDF is read from the source tree copy
# (models/rope_biped/urdf), never from outside the repository.
set(BELAY_RBD_ROPE_BIPED_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../../models/rope_biped/urdf/rope_biped.urdf")
cmake_path(NORMAL_PATH BELAY_RBD_ROPE_BIPED_URDF)

belay_add_test(test_rbd
  SOURCES
    test_rope_biped.cpp
    test_dynamics.cpp
    test_kinematics.cpp
    test_configuration.cpp
    test_urdf_errors.cpp
    test_urdf_limits.cpp
  LIBS belay::rbd)
if(TARGET test_rbd)
  target_compile_definitions(test_rbd PRIVATE BELAY_ROPE_BIPED_URDF="${BELAY_RBD_ROPE_BIPED_URDF}")
endif()

# Tracing the algorithms into belay::sym::Expr (only when core/sym is built).
if(TARGET belay_sym)
  belay_add_test(test_rbd_sym SOURCES test_rbd_sym.cpp LIBS belay::rbd belay::sym)
  if(TARGET test_rbd_sym)
    target_compile_definitions(test_rbd_sym PRIVATE BELAY_ROPE_BIPED_URDF="${BELAY_RBD_ROPE_BIPED_URDF}")
  endif()
endif()
