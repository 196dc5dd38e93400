find_package(GTest REQUIRED)

# One executable per test file; each links the core and GoogleTest's main.
set(FTCLAB_UNIT_TESTS
  allocation_test
  controllers_test
  dynamics_test
  fast_sincos_test
  faults_test
  metrics_test
  montecarlo_results_test
  montecarlo_runner_test
  montecarlo_sampling_test
  montecarlo_spec_test
  montecarlo_statistics_test
  reproduction_test
  scenario_json_test
  simulate_test
)
foreach(test ${FTCLAB_UNIT_TESTS})
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE ftclab::core GTest::gtest_main)
  add_test(NAME ${test} COMMAND ${test})
endforeach()
foreach(test montecarlo_results_test montecarlo_runner_test montecarlo_sampling_test montecarlo_spec_test
             montecarlo_statistics_test)
  target_link_libraries(${test} PRIVATE ftclab::montecarlo)
endforeach()
target_compile_definitions(scenario_json_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(reproduction_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# The CLI, end to end: exit codes, outputs, atomicity.
add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:ftclab>
                                    ${PROJECT_SOURCE_DIR}/examples)

# ftclab mc end to end: outputs, determinism across threads, replay, errors, SIGINT.
add_test(NAME mc_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc_test.sh $<TARGET_FILE:ftclab>
                                   ${PROJECT_SOURCE_DIR}/examples)
