# libFuzzer harnesses (docs/fuzzing.md), built only with -DFTCLAB_FUZZ=ON and
# clang: the libraries are compiled with -fsanitize=fuzzer-no-link,address,
# undefined (top-level CMakeLists.txt), the harnesses linked with
# -fsanitize=fuzzer. Run them with tests/fuzz/run.sh.
set(FTCLAB_FUZZERS fuzz_json_parse fuzz_scenario fuzz_campaign fuzz_tune fuzz_falsify fuzz_http fuzz_urdf fuzz_samples fuzz_shard)
foreach(f ${FTCLAB_FUZZERS})
  add_executable(${f} ${f}.cpp)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${f} PRIVATE ftclab::core)
endforeach()
target_link_libraries(fuzz_campaign PRIVATE ftclab::montecarlo)
target_link_libraries(fuzz_samples PRIVATE ftclab::montecarlo)
target_link_libraries(fuzz_shard PRIVATE ftclab::montecarlo ftclab::distributed)
target_link_libraries(fuzz_tune PRIVATE ftclab::optimizer)
target_link_libraries(fuzz_falsify PRIVATE ftclab::optimizer)
find_package(ZLIB REQUIRED)
target_link_libraries(fuzz_http PRIVATE ftclab::server PkgConfig::HTTPLIB ZLIB::ZLIB Threads::Threads)
add_custom_target(fuzzers DEPENDS ${FTCLAB_FUZZERS})
