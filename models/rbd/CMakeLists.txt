# models/rbd: belay's rigid-body dynamics (kinematic tree from URDF, RNEA, CRBA,
# Jacobians, centre of mass, Lie-group configuration space), templated on the scalar.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdfdom's XML parser (cycle pre-check)
belay_add_library(rbd
  SOURCES
    src/model.cpp
    src/urdf.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::URDFDOM PkgConfig::TINYXML)
# Eigen's alignment and allocator pinned (BELAY_EIGEN_DEFINITIONS, the top-level CMakeLists.txt):
# a Model's matrices are allocated here and freed by the plugins and programs that use it.
target_compile_definitions(belay_rbd PUBLIC ${BELAY_EIGEN_DEFINITIONS})
