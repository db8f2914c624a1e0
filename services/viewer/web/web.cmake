# The msk-viewer page as a build step: installs its npm packages (three.js, and the test
# tools playwright-core and pngjs) from the lock file, and lays out the web root the bridge
# serves, as index.html's import map expects:
#
#   www/index.html, www/style.css, www/src/*.js
#   www/three/build/*                       (node_modules/three/build)
#   www/three/examples/jsm/<addon>          (the addons the page imports, and theirs)
#
# include()d from services/viewer/CMakeLists.txt. Defines the target msk_viewer_web (ALL) and
# sets MSK_VIEWER_WEB_ROOT to the www directory (the bridge's default web root) and
# MSK_VIEWER_WEB_DIR to this source directory (for the browser tests in test/).

find_program(NPM npm REQUIRED)

set(MSK_VIEWER_WEB_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(MSK_VIEWER_WEB_ROOT "${CMAKE_BINARY_DIR}/services/viewer/www")
set(_web_src "${MSK_VIEWER_WEB_DIR}")
set(_web_out "${MSK_VIEWER_WEB_ROOT}")
set(_web_stamps "${CMAKE_BINARY_DIR}/services/viewer/web-stamps")

# Addons under three/examples/jsm that the page imports, each with whatever it imports from
# the addons in turn (OrbitControls imports only 'three' itself). A new addon import in
# src/ must be added here, or the page fails to load it from the bridge.
set(MSK_VIEWER_THREE_ADDONS controls/OrbitControls.js)

# (a) npm ci when package-lock.json (or package.json) changed, or node_modules is missing.
# npm writes node_modules/.package-lock.json on every install: as a byproduct Ninja reruns
# the command when it is missing, i.e. when node_modules was deleted.
set(_npm_stamp "${_web_stamps}/npm-ci.stamp")
add_custom_command(
  OUTPUT "${_npm_stamp}"
  BYPRODUCTS "${_web_src}/node_modules/.package-lock.json"
  COMMAND "${NPM}" ci --no-audit --no-fund
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_web_stamps}"
  COMMAND "${CMAKE_COMMAND}" -E touch "${_npm_stamp}"
  DEPENDS "${_web_src}/package-lock.json" "${_web_src}/package.json"
  WORKING_DIRECTORY "${_web_src}"
  COMMENT "msk-viewer page: npm ci in ${_web_src}"
  VERBATIM)

# (b) The page's own files, each copied when it changes. CONFIGURE_DEPENDS: a new module
# in src/ is picked up without re-running cmake by hand.
file(GLOB _web_modules CONFIGURE_DEPENDS RELATIVE "${_web_src}" "${_web_src}/src/*.js")
set(_web_outputs "")
foreach(_file index.html style.css ${_web_modules})
  add_custom_command(
    OUTPUT "${_web_out}/${_file}"
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_web_src}/${_file}" "${_web_out}/${_file}"
    DEPENDS "${_web_src}/${_file}"
    COMMENT "msk-viewer page: ${_file}"
    VERBATIM)
  list(APPEND _web_outputs "${_web_out}/${_file}")
endforeach()

# three.js from node_modules: its file names are not known before npm ci has run (a fresh
# clone is configured first), so the build directory is copied whole, after npm ci.
set(_three "${_web_src}/node_modules/three")
set(_three_stamp "${_web_stamps}/three.stamp")
set(_three_copy
  COMMAND "${CMAKE_COMMAND}" -E rm -rf "${_web_out}/three"
  COMMAND "${CMAKE_COMMAND}" -E copy_directory "${_three}/build" "${_web_out}/three/build")
foreach(_addon IN LISTS MSK_VIEWER_THREE_ADDONS)
  list(APPEND _three_copy COMMAND "${CMAKE_COMMAND}" -E copy
    "${_three}/examples/jsm/${_addon}" "${_web_out}/three/examples/jsm/${_addon}")
endforeach()
# The byproducts make Ninja copy again when the www copy was deleted.
set(_three_files "${_web_out}/three/build/three.module.js" "${_web_out}/three/build/three.core.js")
foreach(_addon IN LISTS MSK_VIEWER_THREE_ADDONS)
  list(APPEND _three_files "${_web_out}/three/examples/jsm/${_addon}")
endforeach()
add_custom_command(
  OUTPUT "${_three_stamp}"
  BYPRODUCTS ${_three_files}
  ${_three_copy}
  # The licence goes with the copy of the library.
  COMMAND "${CMAKE_COMMAND}" -E copy "${_three}/LICENSE" "${_web_out}/three/LICENSE"
  COMMAND "${CMAKE_COMMAND}" -E touch "${_three_stamp}"
  DEPENDS "${_npm_stamp}"
  COMMENT "msk-viewer page: three.js into ${_web_out}/three"
  VERBATIM)

add_custom_target(msk_viewer_web ALL DEPENDS ${_web_outputs} "${_three_stamp}")

unset(_web_src)
unset(_web_out)
unset(_web_stamps)
unset(_web_modules)
unset(_web_outputs)
unset(_three)
unset(_three_stamp)
unset(_three_copy)
unset(_three_files)
unset(_addon)
unset(_file)
unset(_npm_stamp)
