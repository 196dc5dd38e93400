add_executable(ftclab_bench core_bench.cpp)
target_link_libraries(ftclab_bench PRIVATE ftclab::core benchmark::benchmark)

# Monte-Carlo throughput and parallel efficiency (runs/s for 1 and 2 threads).
add_executable(montecarlo_bench montecarlo_bench.cpp)
target_link_libraries(montecarlo_bench PRIVATE ftclab::montecarlo benchmark::benchmark)
