# belay view: the command (view_cmd.cpp), the page's data (library belay_view_scene, also used by
# tests/view) and the page's JavaScript. The JavaScript is bundled at build time: `npm ci` installs
# the pinned packages of package-lock.json (three.js, esbuild, playwright-core for the browser
# tests) into the build tree, then esbuild bundles src/main.js with three.js into one
# belay_view.js, next to a copy of viewer.html (the page template). `belay view` inlines both into
# each page; they are installed to share/belay/view. Without npm (or with -DBELAY_VIEW=OFF) belay
# still builds, and `belay view` says why it cannot write a page.
option(BELAY_VIEW "Bundle the JavaScript of belay view with npm at build time" ON)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BELAY_VIEW_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(belay_view_scene STATIC scene.cpp)
target_include_directories(belay_view_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The robot comes from the result's "visual" block (ocp/visual.hpp), so no model library is linked.
target_link_libraries(belay_view_scene PUBLIC belay::rbd belay::ocp belay::run nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::BELAY_VIEW_URDFDOM fmt::fmt belay_warnings)

set(view_assets ${CMAKE_CURRENT_BINARY_DIR}/assets)  # belay_view.js, viewer.html
set(BELAY_VIEW_ASSETS_DIR ${view_assets} CACHE INTERNAL "belay view's assets in the build tree")
set(BELAY_VIEW_NODE_MODULES ${CMAKE_CURRENT_BINARY_DIR}/npm/node_modules
    CACHE INTERNAL "node_modules of belay view's pinned npm packages (build tree)")
find_program(BELAY_NPM npm)
find_program(BELAY_NODE node)
set(view_note "")
if(NOT BELAY_VIEW)
  set(view_note "belay was configured with -DBELAY_VIEW=OFF")
elseif(NOT BELAY_NPM OR NOT BELAY_NODE)
  set(view_note "node and npm were not found when belay was configured: install them (Debian: apt-get install nodejs npm, as scripts/install-deps does), then re-run cmake and rebuild")
  message(WARNING "belay view: ${view_note}")
endif()
set(BELAY_VIEW_BUNDLED OFF CACHE INTERNAL "belay view's JavaScript is bundled by the build")
set(BELAY_VIEW_NOTE "${view_note}" CACHE INTERNAL "why belay view's JavaScript is not bundled")
if(view_note STREQUAL "")
  set(BELAY_VIEW_BUNDLED ON CACHE INTERNAL "belay view's JavaScript is bundled by the build")
  file(GLOB view_js CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  add_custom_command(OUTPUT ${view_assets}/stamp
    COMMAND ${CMAKE_COMMAND} -DNPM=${BELAY_NPM} -DNODE=${BELAY_NODE}
            -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/npm
            -DOUT=${view_assets} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_assets.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
            ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/build_assets.cmake ${CMAKE_CURRENT_SOURCE_DIR}/bundle.cjs
            ${view_js}
    BYPRODUCTS ${view_assets}/belay_view.js ${view_assets}/viewer.html
    COMMENT "belay view: npm ci and esbuild (three.js + the viewer -> belay_view.js)"
    VERBATIM)
  add_custom_target(belay_view_assets ALL DEPENDS ${view_assets}/stamp)
  add_dependencies(belay belay_view_assets)
  install(FILES ${view_assets}/belay_view.js ${view_assets}/viewer.html
          DESTINATION ${CMAKE_INSTALL_DATADIR}/belay/view OPTIONAL)
endif()

target_sources(belay PRIVATE view_cmd.cpp)
target_link_libraries(belay PRIVATE belay_view_scene)
file(RELATIVE_PATH view_rel ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/belay/view)
target_compile_definitions(belay PRIVATE BELAY_VIEW_ASSETS_INSTALLED="${view_rel}"
  BELAY_VIEW_ASSETS_BUILD="${view_assets}" BELAY_VIEW_CONFIGURE_NOTE="${view_note}")
