# core/stageqp: the stage-form QP of an interior-point Newton step and its KKT solvers (a dense
# reference and the Riccati recursion).
find_package(Threads REQUIRED)
belay_add_library(stageqp
  SOURCES
    src/stage_qp.cpp
    src/dense.cpp
    src/riccati.cpp
    src/small_gemm.cpp
    src/gmres.cpp
  PUBLIC_DEPS Eigen3::Eigen)

# libxsmm's code generator (Debian's libxsmm-dev: static libraries only) for the recursion's
# small products (src/small_gemm.hpp): only libxsmmgen, which generates a kernel's machine code
# and has no global state, not libxsmm's runtime. Linked in with its symbols hidden, so that a
# program that uses another libxsmm does not see ours. Without it the products stay Eigen's.
option(BELAY_WITH_LIBXSMM "Generate the Riccati recursion's small products with libxsmm if found" ON)
if(BELAY_WITH_LIBXSMM)
  find_path(LIBXSMM_INCLUDE_DIR libxsmm_generator.h)
  find_library(LIBXSMM_GEN_LIBRARY NAMES libxsmmgen.a xsmmgen)
  if(LIBXSMM_INCLUDE_DIR AND LIBXSMM_GEN_LIBRARY)
    message(STATUS "stageqp: libxsmm's generator ${LIBXSMM_GEN_LIBRARY}")
    target_compile_definitions(belay_stageqp PRIVATE BELAY_HAVE_LIBXSMM)
    target_include_directories(belay_stageqp SYSTEM PRIVATE ${LIBXSMM_INCLUDE_DIR})
    target_link_libraries(belay_stageqp PRIVATE $<BUILD_INTERFACE:${LIBXSMM_GEN_LIBRARY}>
      ${CMAKE_DL_LIBS} Threads::Threads)
    target_link_options(belay_stageqp PRIVATE "LINKER:--exclude-libs,libxsmmgen.a")
  elseif("$ENV{BELAY_REQUIRE_LIBXSMM}")
    message(FATAL_ERROR "belay: BELAY_REQUIRE_LIBXSMM is set but libxsmm's generator "
                        "(libxsmmgen.a, libxsmm_generator.h: Debian's libxsmm-dev) was not found")
  else()
    message(STATUS "stageqp: libxsmm not found; the recursion's products use Eigen")
  endif()
endif()
