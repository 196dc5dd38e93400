add_executable(ftclab
  main.cpp
  reproduce_command.cpp
  simulate_command.cpp
)
target_link_libraries(ftclab PRIVATE ftclab::core CLI11::CLI11)
