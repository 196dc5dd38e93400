add_executable(ftclab_bench core_bench.cpp)
target_link_libraries(ftclab_bench PRIVATE ftclab::core benchmark::benchmark)

# Monte-Carlo throughput and parallel efficiency (runs/s for 1 and 2 threads).
add_executable(montecarlo_bench montecarlo_bench.cpp)
target_link_libraries(montecarlo_bench PRIVATE ftclab::montecarlo benchmark::benchmark)

# A sample's setup: typed setters against the JSON route (planar and 7-joint URDF campaigns).
add_executable(sample_setup_bench sample_setup_bench.cpp)
target_link_libraries(sample_setup_bench PRIVATE ftclab::montecarlo benchmark::benchmark)
target_compile_definitions(sample_setup_bench PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# The plugin ABI's overhead: built-in CTC against the same law as a plugin.
enable_language(C)
add_library(bench_ctc_plugin MODULE ${PROJECT_SOURCE_DIR}/tests/plugins/ctc_plugin.c)
target_link_libraries(bench_ctc_plugin PRIVATE ftclab::controller_plugin)
add_executable(plugin_bench plugin_bench.cpp)
target_link_libraries(plugin_bench PRIVATE ftclab::core benchmark::benchmark)
target_compile_definitions(plugin_bench PRIVATE FTCLAB_BENCH_CTC_PLUGIN="$<TARGET_FILE:bench_ctc_plugin>")
add_dependencies(plugin_bench bench_ctc_plugin)

# The spatial path on the 7-joint example arm: the parts of a stage and a whole run.
add_executable(spatial_bench spatial_bench.cpp)
target_link_libraries(spatial_bench PRIVATE ftclab::core benchmark::benchmark)
target_compile_definitions(spatial_bench PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# SIMD lanes: a batch of 8 paper runs against 8 lone runs, per controller and instruction set.
add_executable(lanes_bench lanes_bench.cpp)
target_link_libraries(lanes_bench PRIVATE ftclab::core benchmark::benchmark)

# The benchmarks read the libraries' precompiled headers (cmake/precompiled_headers.cmake).
get_property(ftclab_bench_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(target ${ftclab_bench_targets})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    ftclab_use_pch(${target})
  endif()
endforeach()
