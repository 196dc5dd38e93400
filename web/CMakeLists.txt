# The results page (static HTML/CSS/JS modules with plotly and a CodeMirror
# bundle made by esbuild, all from npm), built
# into ${CMAKE_CURRENT_BINARY_DIR}/dist for `ftclab serve --web`, and its tests:
# unit tests of the pure modules (node --test), the end-to-end test in Debian's
# chromium against a mock server, and the same against the real `ftclab serve`.
find_program(FTCLAB_NODE node)
find_program(FTCLAB_NPM npm)
if(NOT FTCLAB_NODE OR NOT FTCLAB_NPM)
  message(WARNING "web: node or npm not found (scripts/install-deps installs them): the results page is not built or tested")
  return()
endif()

set(FTCLAB_WEB_DIST ${CMAKE_CURRENT_BINARY_DIR}/dist CACHE INTERNAL "the built results page, for ftclab serve --web")
file(GLOB_RECURSE web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/* ${CMAKE_CURRENT_SOURCE_DIR}/vendor-src/*)
file(GLOB web_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*/*.json ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.json)

add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ensure-deps.sh
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "web: npm packages (npm ci when missing or the lock changed)")
add_custom_command(
  OUTPUT ${FTCLAB_WEB_DIST}/index.html
  COMMAND ${FTCLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --out ${FTCLAB_WEB_DIST} --examples ${PROJECT_SOURCE_DIR}/examples
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${web_sources} ${web_examples}
  COMMENT "web: building the results page into ${FTCLAB_WEB_DIST}")
add_custom_target(web ALL DEPENDS ${FTCLAB_WEB_DIST}/index.html)
# Beside the installed executable, where `ftclab serve` looks first (server/CMakeLists.txt).
install(DIRECTORY ${FTCLAB_WEB_DIST}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ftclab/web)

if(NOT FTCLAB_BUILD_TESTS)
  return()
endif()
set(chromium_path /usr/bin/chromium)

# The page's tests run in the Release build only: the page is the same in
# every build, and every route and job kind it calls is run under the
# sanitizers by the server tests (docs/testing.md).
if(FTCLAB_SANITIZE)
  return()
endif()

# Pure modules (CSV, traces, statistics, JSON Pointer location, claims, schema
# assistance), and the browser run against the mock.
add_test(NAME web_unit COMMAND ${FTCLAB_NODE} --test test/unit/ WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME web_e2e_mock
         COMMAND ${FTCLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/e2e.mjs --mock --web ${FTCLAB_WEB_DIST}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e-mock --chromium ${chromium_path})
set_tests_properties(web_e2e_mock PROPERTIES TIMEOUT 600 RESOURCE_LOCK chromium COST 55)

# The page against the real `ftclab serve --plugin` (the example plugin of
# examples/plugins; temporary data folder, free port);
# screenshots in ${CMAKE_CURRENT_BINARY_DIR}/e2e. Skipped (exit 77) only while
# the ftclab binary has no serve subcommand.
add_test(NAME web_e2e
         COMMAND ${FTCLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/e2e.mjs --ftclab $<TARGET_FILE:ftclab> --web ${FTCLAB_WEB_DIST}
                 --plugin $<TARGET_FILE:adaptive_smc>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e --chromium ${chromium_path})
set_tests_properties(web_e2e PROPERTIES TIMEOUT 900 RESOURCE_LOCK chromium SKIP_RETURN_CODE 77 COST 60)

# The report file (`ftclab report`): a campaign's and a tuning run's reports,
# made by the CLI here, opened from file:// in chromium offline; any request
# outside the file fails it. Screenshots in ${CMAKE_CURRENT_BINARY_DIR}/report-e2e.
add_test(NAME web_report_e2e
         COMMAND ${FTCLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/report-e2e.mjs --ftclab $<TARGET_FILE:ftclab> --web ${FTCLAB_WEB_DIST}
                 --examples ${PROJECT_SOURCE_DIR}/examples --out ${CMAKE_CURRENT_BINARY_DIR}/report-e2e --chromium ${chromium_path})
set_tests_properties(web_report_e2e PROPERTIES TIMEOUT 600 RESOURCE_LOCK chromium COST 20)
