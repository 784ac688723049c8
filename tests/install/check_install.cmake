# cmake -P script: install, then configure, build and run the consumer.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(installed include/belay/sym.hpp lib/cmake/belay/belayConfig.cmake lib/pkgconfig/belay.pc)
# core/stageqp's x86-64-v3 build goes beside the portable one, where the loader looks for it.
if(EXISTS ${BUILD_DIR}/core/stageqp/glibc-hwcaps/x86-64-v3)
  list(APPEND installed lib/glibc-hwcaps/x86-64-v3/libbelay_stageqp.so.0.1)
endif()
foreach(f ${installed})
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# 1. CMake package.
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
if(NOT LAST_OUTPUT MATCHES "consumer ok")
  message(FATAL_ERROR "consumer printed: ${LAST_OUTPUT}")
endif()

# 2. pkg-config.
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run(pkg-config --cflags --libs belay)
string(STRIP "${LAST_OUTPUT}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${CXX} -std=c++20 ${CONSUMER_DIR}/main.cpp ${flags} -Wl,-rpath,${prefix}/lib -o ${WORK_DIR}/consumer_pc)
run(${WORK_DIR}/consumer_pc)
if(NOT LAST_OUTPUT MATCHES "consumer ok")
  message(FATAL_ERROR "pkg-config consumer printed: ${LAST_OUTPUT}")
endif()
message(STATUS "install consumer: ok")

# 3. Plugins built outside the tree against the installed package (the installed
#    BelayPlugin.cmake), used by the installed `belay solve`.
run(${CMAKE_COMMAND} -S ${PLUGINS_DIR} -B ${WORK_DIR}/plugins -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/plugins)
set(belay ${prefix}/bin/belay)
set(installed_plugins ${prefix}/lib/belay/plugins)
if(NOT EXISTS ${belay})
  message(FATAL_ERROR "not installed: bin/belay")
endif()

# solve <name> <plugin dirs...>: runs the installed belay on problem.yaml with BELAY_PLUGIN_PATH
# = the given directories then the prefix's plugins; sets solve_rc, solve_out.
function(solve name)
  set(path "")
  foreach(d ${ARGN})
    string(APPEND path "${WORK_DIR}/plugins/${d}:")
  endforeach()
  string(APPEND path "${installed_plugins}")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env BELAY_PLUGIN_PATH=${path}
            ${belay} solve ${PLUGINS_DIR}/problem.yaml -o ${WORK_DIR}/solve_${name}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(solve_rc "${rc}" PARENT_SCOPE)
  set(solve_out "${out}\n${err}" PARENT_SCOPE)
endfunction()

function(expect_in text)  # expect_in(<what> <part>...): every part occurs in solve_out
  foreach(part ${ARGN})
    string(FIND "${solve_out}" "${part}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${text}: expected '${part}' in the output of belay solve:\n${solve_out}")
    endif()
  endforeach()
endfunction()

# The good plugins: the solve succeeds with the closed-form objective (problem.yaml):
# mass^2 * 12 / (1 - h^2) with mass 2, h = 0.1. (Needs the Ipopt plugin; the refusals below come
# before the solver is looked for.)
set(objective "(not solved: belay was built without Ipopt)")
if(WITH_IPOPT)
  solve(good models terms)
  if(NOT solve_rc EQUAL 0)
    message(FATAL_ERROR "belay solve with the out-of-tree plugins failed (${solve_rc}):\n${solve_out}")
  endif()
  file(READ ${WORK_DIR}/solve_good/result.json result)
  string(JSON success GET "${result}" success)
  string(JSON objective GET "${result}" stats objective)
  if(NOT success)
    message(FATAL_ERROR "result.json: success is ${success}")
  endif()
  # CMake's math() is integer-only: compare in units of 1e-9, |objective - 48/0.99| < 1e-6.
  string(REGEX MATCH "^([0-9]+)\\.([0-9]*)" m "${objective}")
  if(NOT m)
    message(FATAL_ERROR "result.json: objective '${objective}' is not a positive decimal")
  endif()
  string(SUBSTRING "${CMAKE_MATCH_2}000000000" 0 9 frac)
  math(EXPR objective_e9 "${CMAKE_MATCH_1} * 1000000000 + ${frac}")
  math(EXPR expected_e9 "48000000000 * 100 / 99")  # 48.484848484
  math(EXPR diff "${objective_e9} - ${expected_e9}")
  if(diff LESS -1000 OR diff GREATER 1000)
    message(FATAL_ERROR "result.json: objective ${objective}, expected 48/0.99 = 48.4848485")
  endif()
  set(solve_out "${result}")
  expect_in("result.json plugins" "double_integrator" "control_effort" "3.1.4" "0.2.0")
endif()

# The same model built for plugin API version 1: refused, naming the plugin, its version and
# both builds.
solve(stale_api stale_api terms)
if(solve_rc EQUAL 0)
  message(FATAL_ERROR "belay solve accepted a model plugin of plugin API version 1:\n${solve_out}")
endif()
expect_in("stale API version"
  "model plugin 'double_integrator' in ${WORK_DIR}/plugins/stale_api/libexternal_double_integrator_api1.so is unusable"
  "model plugin 'double_integrator' 3.1.4 was built against belay ${BELAY_VERSION}, plugin API version 1,"
  "but this is belay ${BELAY_VERSION}, plugin API version ${BELAY_PLUGIN_API_VERSION},")

# The same model implementing an old Model interface name: refused at create, naming both.
solve(stale_interface stale_interface terms)
if(solve_rc EQUAL 0)
  message(FATAL_ERROR "belay solve accepted a model plugin of an old interface:\n${solve_out}")
endif()
expect_in("stale interface"
  "libexternal_double_integrator_old.so) implements interface 'belay::ocp::Model/0', but 'belay::ocp::Model/"
  "'double_integrator' 3.1.4 was built against belay ${BELAY_VERSION}, plugin API version ${BELAY_PLUGIN_API_VERSION},"
  "(the same as this belay); rebuild the plugin against this belay's headers")

# `belay plugins` lists the refused library with the reason.
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env BELAY_PLUGIN_PATH=${WORK_DIR}/plugins/stale_interface
          ${belay} plugins --brief
  RESULT_VARIABLE rc OUTPUT_VARIABLE solve_out ERROR_VARIABLE err)
expect_in("belay plugins"
  "libraries that could not be used"
  "libexternal_double_integrator_old.so: model plugin 'double_integrator' (")
message(STATUS "out-of-tree plugins: ok (objective ${objective})")
