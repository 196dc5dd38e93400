add_executable(ftclab
  falsify_command.cpp
  main.cpp
  mc_command.cpp
  reproduce_command.cpp
  serve_command.cpp
  simulate_command.cpp
  stop_signals.cpp
  tune_command.cpp
)
target_link_libraries(ftclab PRIVATE ftclab::core CLI11::CLI11)
target_link_libraries(ftclab PRIVATE ftclab::montecarlo)
target_link_libraries(ftclab PRIVATE ftclab::server)
target_link_libraries(ftclab PRIVATE ftclab::optimizer)
