add_executable(ftclab
  compare_command.cpp
  controllers_command.cpp
  schema_command.cpp
  falsify_command.cpp
  main.cpp
  mc_command.cpp
  merge_command.cpp
  process_ranks.cpp
  report_command.cpp
  reproduce_command.cpp
  result_folder.cpp
  serve_command.cpp
  set_overrides.cpp
  simulate_command.cpp
  store_command.cpp
  stop_signals.cpp
  tune_command.cpp
  tune_progress_text.cpp
)
target_link_libraries(ftclab PRIVATE ftclab::core CLI11::CLI11)
ftclab_use_pch(ftclab)
target_link_libraries(ftclab PRIVATE ftclab::montecarlo ftclab::distributed)
target_link_libraries(ftclab PRIVATE ftclab::server)
target_link_libraries(ftclab PRIVATE ftclab::optimizer)

# The JSON Schemas of the documents, for editors: build/schemas/<kind>.json
# (the examples' "$schema" points here; docs/scenario.md, "Schema"). Not when
# the build makes binaries this machine cannot run.
if(NOT CMAKE_CROSSCOMPILING OR CMAKE_CROSSCOMPILING_EMULATOR)
  add_custom_command(TARGET ftclab POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory "${PROJECT_BINARY_DIR}/schemas"
    COMMAND ftclab schema --write-dir "${PROJECT_BINARY_DIR}/schemas"
    VERBATIM)
endif()
target_compile_definitions(ftclab PRIVATE FTCLAB_VERSION="${PROJECT_VERSION}")
