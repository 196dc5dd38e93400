add_executable(ftclab
  compare_command.cpp
  controllers_command.cpp
  falsify_command.cpp
  main.cpp
  mc_command.cpp
  merge_command.cpp
  process_ranks.cpp
  reproduce_command.cpp
  serve_command.cpp
  simulate_command.cpp
  store_command.cpp
  stop_signals.cpp
  tune_command.cpp
  tune_progress_text.cpp
)
target_link_libraries(ftclab PRIVATE ftclab::core CLI11::CLI11)
target_link_libraries(ftclab PRIVATE ftclab::montecarlo ftclab::distributed)
target_link_libraries(ftclab PRIVATE ftclab::server)
target_link_libraries(ftclab PRIVATE ftclab::optimizer)
