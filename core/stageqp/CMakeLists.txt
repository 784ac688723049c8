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
    src/stage_threads.cpp
  PUBLIC_DEPS Eigen3::Eigen)
# Eigen's alignment and allocator pinned (BELAY_EIGEN_DEFINITIONS, the top-level CMakeLists.txt):
# the matrices of a StageQp are allocated by one library and freed by another, built for another
# CPU.
target_compile_definitions(belay_stageqp PUBLIC ${BELAY_EIGEN_DEFINITIONS})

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
  elseif("$ENV{BELAY_REQUIRE_LIBXSMM}")
    message(FATAL_ERROR "belay: BELAY_REQUIRE_LIBXSMM is set but libxsmm's generator "
                        "(libxsmmgen.a, libxsmm_generator.h: Debian's libxsmm-dev) was not found")
  else()
    message(STATUS "stageqp: libxsmm not found; the recursion's products use Eigen")
  endif()
endif()

# What both builds of the library (below) share: libxsmm, and the exported symbols.
function(belay_stageqp_setup target)
  target_link_libraries(${target} PRIVATE Threads::Threads)  # StageThreads
  if(BELAY_WITH_LIBXSMM AND LIBXSMM_INCLUDE_DIR AND LIBXSMM_GEN_LIBRARY)
    target_compile_definitions(${target} PRIVATE BELAY_HAVE_LIBXSMM)
    target_include_directories(${target} SYSTEM PRIVATE ${LIBXSMM_INCLUDE_DIR})
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${LIBXSMM_GEN_LIBRARY}>
      ${CMAKE_DL_LIBS} Threads::Threads)
    target_link_options(${target} PRIVATE "LINKER:--exclude-libs,libxsmmgen.a")
  endif()
  if(BUILD_SHARED_LIBS)
    target_link_options(${target} PRIVATE
      "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map" "LINKER:-Bsymbolic-functions")
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
  endif()
endfunction()
belay_stageqp_setup(belay_stageqp)
# build_target(): "portable", or the -march of a build for one CPU.
set(stageqp_build portable)
if(CMAKE_CXX_FLAGS MATCHES "-march=([^ ]+)")
  set(stageqp_build "${CMAKE_MATCH_1}")
endif()
target_compile_definitions(belay_stageqp PRIVATE BELAY_STAGEQP_BUILD="${stageqp_build}")
set_property(GLOBAL PROPERTY BELAY_STAGEQP_BUILD "${stageqp_build}")  # (tests/stageqp)

# The same library built for x86-64-v3 (AVX2 and FMA), installed beside the portable one in
# glibc-hwcaps/x86-64-v3/ with the same soname: on a CPU that has them the dynamic loader picks it
# for every program and plugin that links libbelay_stageqp (glibc >= 2.33; Debian 12 has 2.36),
# anywhere else the portable one. The sweeps, products and refinement of a KKT solve are bound by
# SSE2's two doubles per instruction in the portable build (docs/performance.md, "core/stageqp
# for x86-64-v3"). Eigen's alignment and allocator are pinned as in the portable build (above), so
# that matrices allocated by one build are freed by the other; and the library exports only
# belay's symbols (exports.map), so that neither binds to the other's Eigen instantiations.
# GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 makes the loader take the portable library (its round-off).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v3 BELAY_HAVE_MARCH_X86_64_V3)
set(belay_hwcaps_default OFF)
if(BUILD_SHARED_LIBS AND BELAY_HAVE_MARCH_X86_64_V3 AND CMAKE_SYSTEM_NAME STREQUAL "Linux"
   AND NOT CMAKE_CXX_FLAGS MATCHES "-march=|-fsanitize")
  set(belay_hwcaps_default ON)
endif()
option(BELAY_STAGEQP_HWCAPS "Also build core/stageqp for x86-64-v3 (glibc-hwcaps)" ${belay_hwcaps_default})
if(BELAY_STAGEQP_HWCAPS)
  get_target_property(stageqp_sources belay_stageqp SOURCES)
  add_library(belay_stageqp_x86_64_v3 SHARED ${stageqp_sources})
  set_target_properties(belay_stageqp_x86_64_v3 PROPERTIES OUTPUT_NAME belay_stageqp
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/glibc-hwcaps/x86-64-v3)
  target_include_directories(belay_stageqp_x86_64_v3 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(belay_stageqp_x86_64_v3 PRIVATE -march=x86-64-v3)
  target_compile_definitions(belay_stageqp_x86_64_v3 PRIVATE ${BELAY_EIGEN_DEFINITIONS}
                             BELAY_STAGEQP_BUILD="x86-64-v3")
  target_link_libraries(belay_stageqp_x86_64_v3 PUBLIC Eigen3::Eigen PRIVATE belay_warnings)
  belay_stageqp_setup(belay_stageqp_x86_64_v3)
  # Built with the portable library, so that whatever links that finds the variant beside it.
  add_dependencies(belay_stageqp belay_stageqp_x86_64_v3)
  install(TARGETS belay_stageqp_x86_64_v3
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glibc-hwcaps/x86-64-v3 NAMELINK_SKIP)
endif()
