cmake_minimum_required(VERSION 3.25)
project(belay VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Solver-agnostic optimal-control framework with run-time plugins")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(BELAY_BUILD_TESTS "Build the test suite" ON)
option(BELAY_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(BELAY_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# libFuzzer harnesses of the loaders (fuzz/): needs clang; the "fuzz" preset sets it up.
option(BELAY_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
# Shared by default: plugins and applications must share one instance of each
# core library (core/sym's expression table, the plugin registry).
option(BUILD_SHARED_LIBS "Build belay's libraries as shared libraries" ON)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings for belay's own targets (not imposed on consumers).
add_library(belay_warnings INTERFACE)
target_compile_options(belay_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${BELAY_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 at -O3 reports -Wrestrict inside std::string's own code (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Eigen's alignment and allocator, the same for every belay target and consumer: public compile
# definitions of the libraries whose Eigen objects cross their boundary (core/sym, models/rbd,
# core/stageqp) and belay.pc's Cflags, so that code built with other -march flags (a consumer's
# -march=native, core/stageqp's x86-64-v3 build) allocates and frees alike. The alignment alone
# does not do it: with AVX Eigen still aligns its allocations to 32 bytes (its default alignment
# is the ideal one), by over-allocating with malloc and keeping the original pointer before the
# block; where 16 bytes suffice it calls malloc and free directly, and freeing one kind of block
# the other way corrupts the heap. Eigen's own allocator everywhere frees either kind.
set(BELAY_EIGEN_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)

# belay_add_library(<name> <dir>): a module library with public headers in <dir>/include.
function(belay_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(belay_${name} ${ARG_SOURCES})
  add_library(belay::${name} ALIAS belay_${name})
  set_target_properties(belay_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME belay_${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(belay_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(belay_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE $<BUILD_INTERFACE:belay_warnings> ${ARG_PRIVATE_DEPS})
  install(TARGETS belay_${name} EXPORT belayTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY BELAY_LIBRARIES belay_${name})
endfunction()

if(BELAY_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_library(belay_catch_main STATIC tests/catch_main.cpp)
  target_link_libraries(belay_catch_main PUBLIC Catch2::Catch2)
endif()

# belay_add_test(<name> SOURCES ... LIBS ...): one Catch2 executable, its cases discovered by CTest.
function(belay_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT BELAY_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE belay_catch_main belay_warnings ${ARG_LIBS})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
endfunction()

# Modules in layering order (docs/architecture.md): a lower one never links a higher one.
foreach(dir core/sym models/rbd core/config core/plugin core/nlp core/stageqp core/ocp core/run
            plugins/ipopt plugins/nlopt plugins/riccati integrators transcriptions terms models/classic
            models/formula models/rope_biped)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(BELAY_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/belay/CMakeLists.txt)
  add_subdirectory(apps/belay)
endif()
# The Python package `belay` (docs/python.md), when pybind11 is found.
add_subdirectory(python)
if(BELAY_BUILD_TESTS)
  add_subdirectory(tests)
  if(TARGET belay_python)
    add_subdirectory(tests/python)
  endif()
endif()
if(BELAY_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- package export: find_package(belay) and pkg-config ----
install(EXPORT belayTargets NAMESPACE belay:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/belay)
configure_package_config_file(cmake/belayConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/belayConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/belay)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/belayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/belayConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/belayConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/belay)
get_property(belay_libs GLOBAL PROPERTY BELAY_LIBRARIES)
list(REVERSE belay_libs)  # higher layers first, as the linker wants them
list(TRANSFORM belay_libs PREPEND "-l" OUTPUT_VARIABLE belay_pc_libs)
list(JOIN belay_pc_libs " " BELAY_PC_LIBS)
list(TRANSFORM BELAY_EIGEN_DEFINITIONS PREPEND "-D" OUTPUT_VARIABLE belay_pc_eigen)
list(JOIN belay_pc_eigen " " BELAY_PC_EIGEN_CFLAGS)
configure_file(cmake/belay.pc.in ${CMAKE_CURRENT_BINARY_DIR}/belay.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/belay.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
