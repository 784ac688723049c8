# libFuzzer harnesses of belay's loaders (BELAY_BUILD_FUZZERS, the "fuzz" preset: clang-14 with
# -fsanitize=fuzzer,address,undefined). Run one with scripts/fuzz NAME SECONDS; its corpus is
# corpus/NAME (seeded from the project's own files; crashes found are added there and become
# regression tests of their module). See docs/robustness.md.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "BELAY_BUILD_FUZZERS needs clang (libFuzzer): configure with the 'fuzz' "
                      "preset (clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
endif()
function(belay_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARG_LIBS})
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY BELAY_FUZZERS ${name}_fuzzer)
endfunction()
belay_fuzzer(config LIBS belay::config belay::run)
belay_fuzzer(urdf LIBS belay::rbd)
belay_fuzzer(formula LIBS belay::sym)
belay_fuzzer(result LIBS belay::run)
belay_fuzzer(stageqp LIBS belay::stageqp)
get_property(fuzzers GLOBAL PROPERTY BELAY_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
