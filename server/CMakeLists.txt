# The HTTP/JSON job service: job store (SQLite), worker pool, routes (cpp-httplib).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json FTCLAB_OPENAPI_JSON)
configure_file(openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)

add_library(ftclab_server STATIC
  api_routes.cpp
  child_process.cpp
  connection_gate.cpp
  document_schemas.cpp
  errors.cpp
  http_api.cpp
  http_exchange.cpp
  request_origin.cpp
  job_store.cpp
  job_view.cpp
  store_checksum.cpp
  store_marker.cpp
  store_schema.cpp
  store_maintenance.cpp
  jobs.cpp
  limits_check.cpp
  metrics.cpp
  service.cpp
  slurm_campaign.cpp
  slurm_client.cpp
  report.cpp
  static_files.cpp
  step_cost.cpp
  memory_estimate.cpp
  worker_pool.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
)
add_library(ftclab::server ALIAS ftclab_server)
ftclab_use_pch(ftclab_server)
target_link_libraries(ftclab_server
  PUBLIC ftclab::core ftclab::montecarlo ftclab::distributed
  PRIVATE PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads)
# tune and falsify jobs when the optimizer is built (add_subdirectory(optimizer)
# before this folder); without it they are refused by name.
if(TARGET ftclab::optimizer)
  target_sources(ftclab_server PRIVATE optimizer_jobs.cpp)
  target_link_libraries(ftclab_server PUBLIC ftclab::optimizer)
else()
  target_sources(ftclab_server PRIVATE optimizer_jobs_none.cpp)
endif()
target_compile_definitions(ftclab_server PRIVATE FTCLAB_VERSION="${PROJECT_VERSION}")
# Where `ftclab serve` looks for the results page when --web is not given:
# the installed page beside the executable (web/CMakeLists.txt installs it),
# the built page, then the source tree's web/dist.
file(RELATIVE_PATH ftclab_web_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ftclab/web)
target_compile_definitions(ftclab_server PRIVATE
  FTCLAB_WEB_INSTALL_FROM_BIN="${ftclab_web_from_bin}"
  FTCLAB_WEB_BUILD_DIR="${PROJECT_BINARY_DIR}/web/dist"
  FTCLAB_WEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}/web/dist")
