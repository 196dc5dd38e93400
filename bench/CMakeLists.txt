add_executable(ftclab_bench core_bench.cpp)
target_link_libraries(ftclab_bench PRIVATE ftclab::core benchmark::benchmark)
