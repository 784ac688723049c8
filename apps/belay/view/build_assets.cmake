# cmake -P script of the belay_view_assets build step:
#   -DNPM=npm -DNODE=node -DSRC=apps/belay/view -DWORK=<build>/npm -DOUT=<build>/assets
# Copies package.json and package-lock.json into WORK and runs `npm ci` there when the lock
# file changed since the last successful install, then bundles SRC/src/main.js with three.js into
# OUT/belay_view.js (esbuild, minified, one IIFE) and copies viewer.html next to it. If npm or
# esbuild fails (no registry and no cache, say), the build goes on without the assets: the
# reason is written to OUT/unavailable.txt, where `belay view` reads it, and printed as a warning;
# the stamp is not written, so the next build tries again.
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY ${WORK} ${OUT})
file(REMOVE ${OUT}/unavailable.txt)

function(give_up what output)
  file(REMOVE ${OUT}/belay_view.js ${OUT}/viewer.html)
  string(STRIP "${output}" output)
  file(WRITE ${OUT}/unavailable.txt "${what} failed when belay was built (re-run the build once the npm registry or cache is reachable):\n${output}\n")
  message(WARNING "belay view: ${what} failed, `belay view` will not work:\n${output}")
  file(REMOVE ${OUT}/stamp)  # the next build tries again
  return()
endfunction()

foreach(f package.json package-lock.json)
  configure_file(${SRC}/${f} ${WORK}/${f} COPYONLY)
endforeach()
set(installed_lock ${WORK}/node_modules/.belay-installed-lock.json)
set(need_ci TRUE)
if(EXISTS ${installed_lock} AND EXISTS ${WORK}/node_modules/three/package.json)
  file(SHA256 ${installed_lock} a)
  file(SHA256 ${SRC}/package-lock.json b)
  if(a STREQUAL b)
    set(need_ci FALSE)
  endif()
endif()
if(need_ci)
  # --prefer-offline: the npm cache first, the registry for what it lacks.
  execute_process(COMMAND ${NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
                  WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    give_up("npm ci (in ${WORK})" "${out}${err}")
    return()
  endif()
  configure_file(${SRC}/package-lock.json ${installed_lock} COPYONLY)
endif()

# esbuild through its JavaScript API (bundle.cjs): three is resolved from WORK/node_modules, the
# sources stay in the source tree.
execute_process(
  COMMAND ${NODE} ${SRC}/bundle.cjs ${WORK}/node_modules ${SRC}/src/main.js ${OUT}/belay_view.js.tmp
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  give_up("esbuild" "${out}${err}")
  return()
endif()
if(NOT "${err}" STREQUAL "")
  message(WARNING "belay view: esbuild: ${err}")
endif()
file(RENAME ${OUT}/belay_view.js.tmp ${OUT}/belay_view.js)
configure_file(${SRC}/viewer.html ${OUT}/viewer.html COPYONLY)
file(TOUCH ${OUT}/stamp)
