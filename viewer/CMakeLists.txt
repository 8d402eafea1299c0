# The trace viewer's page (docs/viewer.md), embedded in the revmesh binary.
#
# npm ci installs three.js, esbuild and puppeteer-core from viewer/package-lock.json into
# the build tree (build/viewer/npm/node_modules; the source tree stays clean), then
# viewer/build.mjs bundles viewer/src with esbuild and writes the page as C++ string
# literals (build/viewer/viewer_page.cpp), compiled into revmesh_viewer_page. With
# -DREVMESH_VIEWER=OFF (no Node.js) the page is empty and `revmesh view` says so.
if(REVMESH_VIEWER)
  find_program(REVMESH_NODE NAMES node nodejs DOC "Node.js, to build the viewer's page")
  find_program(REVMESH_NPM NAMES npm DOC "npm, to install the viewer's packages")
  if(NOT REVMESH_NODE OR NOT REVMESH_NPM)
    message(FATAL_ERROR "the trace viewer needs Node.js >= 18 and npm to build: run "
      "scripts/setup.sh (Debian: apt-get install nodejs npm), or configure with "
      "-DREVMESH_VIEWER=OFF to build revmesh without `revmesh view`")
  endif()
  execute_process(COMMAND ${REVMESH_NODE} --version OUTPUT_VARIABLE _node_version
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "^v" "" _node_version "${_node_version}")
  if(_node_version VERSION_LESS 18)
    message(FATAL_ERROR "the viewer needs Node.js 18 or newer, found ${_node_version} "
      "(${REVMESH_NODE}); or configure with -DREVMESH_VIEWER=OFF")
  endif()
  set(REVMESH_NPM_DIR ${CMAKE_CURRENT_BINARY_DIR}/npm CACHE INTERNAL
    "where npm ci installs the viewer's packages (tests/viewer uses puppeteer-core from there)")
  set(_stamp ${REVMESH_NPM_DIR}/node_modules/.package-lock.json)
  file(MAKE_DIRECTORY ${REVMESH_NPM_DIR})
  add_custom_command(OUTPUT ${_stamp}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
      ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${REVMESH_NPM_DIR}
    COMMAND ${REVMESH_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
    WORKING_DIRECTORY ${REVMESH_NPM_DIR}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: three.js, esbuild, puppeteer-core (viewer/package-lock.json)"
    VERBATIM)
  file(GLOB _viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
  set(_page ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
  add_custom_command(OUTPUT ${_page}
    COMMAND ${REVMESH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --modules ${REVMESH_NPM_DIR}
      --out ${_page}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${_viewer_sources} ${_stamp}
    COMMENT "esbuild: the viewer page (viewer/src)"
    VERBATIM)
  add_library(revmesh_viewer_page STATIC ${_page})
else()
  add_library(revmesh_viewer_page STATIC page_off.cpp)
endif()
target_link_libraries(revmesh PRIVATE revmesh_viewer_page)
