find_package(GTest REQUIRED)

# One executable per test file; each links the core and GoogleTest's main.
set(FTCLAB_UNIT_TESTS
  allocation_test
  controllers_test
  driver_lanes_test
  dynamics_test
  fast_sincos_test
  fault_events_test
  faults_test
  json_parse_test
  lanes_test
  metrics_test
  montecarlo_contenders_test
  montecarlo_reliability_test
  montecarlo_results_test
  montecarlo_runner_test
  montecarlo_sample_builder_test
  montecarlo_sampling_test
  montecarlo_sobol_test
  montecarlo_spec_test
  montecarlo_statistics_test
  reliability_test
  sobol_test
  reproduction_test
  rk4_test
  scenario_json_test
  simulate_test
  spatial_dynamics_test
  spatial_lanes_test
  urdf_joints_test
  units_test
  urdf_robot_test
)
# Long integrations that the sanitizer build leaves to the Release build:
# under ASan and UBSan at -O1 they take minutes, and the code they run is run
# there by shorter tests (docs/testing.md lists which).
set(FTCLAB_SANITIZER_SKIPS_reproduction_test Reproduction.PaperRobotAsUrdfGivesTheSameNineRuns)
# reliability_test: the 20-dimensional linear cases (about 4 s of the 8-s Release run) and the target-cov calibration (8 s);
# the 1- and 2-dimensional ones and Subset.TargetCovRepeatsIndependentRunsUntilTheMeanMeetsIt run the same code.
set(FTCLAB_SANITIZER_SKIPS_reliability_test "Subset.TargetCovCalibratedOverRepetitions:Beta/SubsetLinear.CalibratedOverRepetitions/3:Beta/SubsetLinear.CalibratedOverRepetitions/4:Beta/SubsetLinear.CalibratedOverRepetitions/5:Beta/ImportanceLinear.CalibratedOverRepetitions/3:Beta/ImportanceLinear.CalibratedOverRepetitions/4:Beta/ImportanceLinear.CalibratedOverRepetitions/5")
# montecarlo_reliability_test: whole closed-loop estimates (thousands of 20-s runs); the spec, limit-state and
# shard cases stay, and the estimator and the batch runner run under the sanitizers in reliability_test and montecarlo_runner_test.
set(FTCLAB_SANITIZER_SKIPS_montecarlo_reliability_test "ReliabilityClosedLoop.*")
set(FTCLAB_SANITIZER_SKIPS_spatial_dynamics_test "*.EnergyIsConservedWithoutTorques/*:*.MomentumIsConservedUnderJointTorques/*")
# The ramp's and the continuous-control intermittent fault's convergence
# orders (the sampled-data intermittent and every step case stay).
set(FTCLAB_SANITIZER_SKIPS_fault_events_test "EveryKind/FaultOnsets.*/*_ramp:EveryKind/FaultOnsets.*/*_intermittent")
# lanes_test: the 6-link chains and plugin laws (the run-time link count's
# kernels, which the 4- and 20-link chains and the 2-link plugin laws run there
# too), and the 7-joint arm (the spatial kernels, which the two-arm robot runs there).
set(FTCLAB_SANITIZER_SKIPS_lanes_test "Lanes.SixLinks:Lanes.PluginLawsOnSixLinks:Lanes.SevenJointArm")
# Tests whose assertion the sanitizers cannot change, left whole to the
# Release build: allocation_test counts heap allocations in the time-step
# loop; memory_estimate_test measures the heap's peak with its own operator
# new, whose sizes the sanitizers' allocator changes; kdl_reference_test (below) compares whole runs with a numerical
# reference; schema_cli_test checks that the JSON Schemas and the parsers agree
# on every example and on a hundred bad documents (about 200 processes, 54 s
# under the sanitizers), which the fuzz harnesses' parsers and cli_input_test
# cover there; python_client_test checks the Python client (Python code) and
# server_api_doc_test docs/api.md's curl examples, against routes that
# server_api_test, server_input_test and server_hostile_test run under the
# sanitizers; server_reliability_crash_test (90 s there) kills a server in a
# subset campaign, whose stored rows' resume runs under the sanitizers in
# montecarlo_reliability_test and whose kill and restart in server_crash_test.
# The code they run is run under the sanitizers by other tests
# (docs/testing.md lists which).
set(FTCLAB_RELEASE_ONLY_TESTS allocation_test kdl_reference_test memory_estimate_test schema_cli_test
                              python_client_test server_api_doc_test server_reliability_crash_test)
foreach(test ${FTCLAB_UNIT_TESTS})
  if(FTCLAB_SANITIZE AND test IN_LIST FTCLAB_RELEASE_ONLY_TESTS)
    continue()
  endif()
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE ftclab::core GTest::gtest_main)
  if(FTCLAB_SANITIZE AND DEFINED FTCLAB_SANITIZER_SKIPS_${test})
    add_test(NAME ${test} COMMAND ${test} --gtest_filter=-${FTCLAB_SANITIZER_SKIPS_${test}})
  else()
    add_test(NAME ${test} COMMAND ${test})
  endif()
endforeach()
foreach(test lanes_test montecarlo_contenders_test montecarlo_reliability_test montecarlo_results_test montecarlo_runner_test montecarlo_sample_builder_test montecarlo_sampling_test
             montecarlo_sobol_test montecarlo_spec_test montecarlo_statistics_test reliability_test sobol_test units_test)
  target_link_libraries(${test} PRIVATE ftclab::montecarlo)
endforeach()
target_compile_definitions(scenario_json_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(lanes_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(reproduction_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(spatial_lanes_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(urdf_robot_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(montecarlo_sample_builder_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
if(TARGET allocation_test)
  target_compile_definitions(allocation_test PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()

# The layers of core/ (docs/architecture-layers.md): no include cycle between
# its folders, no include of a file that does not exist. Reads the sources only.
add_test(NAME layering_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})

# The CLI, end to end: exit codes, outputs, atomicity.
add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:ftclab>
                                    ${PROJECT_SOURCE_DIR}/examples)

# Hostile documents on the command line: numbers beyond a double, duplicate
# keys, invalid UTF-8, deep nesting, in files and in --set: exit 2 with the path.
add_test(NAME cli_input_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/input_test.sh $<TARGET_FILE:ftclab>
                                          ${PROJECT_SOURCE_DIR}/examples)
# The controller registry end to end: ftclab controllers, the pd law in simulate, mc and tune; a
# plugin in simulate, tune, and in simulate, montecarlo and tune jobs of `ftclab serve --plugin`.
add_test(NAME controllers_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/controllers_test.sh $<TARGET_FILE:ftclab>
                                            ${PROJECT_SOURCE_DIR}/examples $<TARGET_FILE:test_plugin_good>
                                            $<TARGET_FILE:test_plugin_BAD_ABI> $<TARGET_FILE:test_plugin_BAD_STATE_SIZE>)

# The documents' JSON Schemas checked by a real validator against their parsers.
if(NOT (FTCLAB_SANITIZE AND schema_cli_test IN_LIST FTCLAB_RELEASE_ONLY_TESTS))
  add_test(NAME schema_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/schema_test.sh $<TARGET_FILE:ftclab>
                                         ${PROJECT_SOURCE_DIR}/examples $<TARGET_FILE:test_plugin_good>)
endif()

# A plugin author's path: cmake --install into a temporary prefix, the example
# plugin built out of tree with find_package(ftclab), run by the installed ftclab.
add_test(NAME install_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${PROJECT_BINARY_DIR}
                                        ${PROJECT_SOURCE_DIR})
set_tests_properties(install_test PROPERTIES TIMEOUT 600)

# ftclab mc end to end: outputs, determinism across threads, replay, errors, SIGINT.
add_test(NAME urdf_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/urdf_test.sh $<TARGET_FILE:ftclab>
                                     ${PROJECT_SOURCE_DIR}/examples ${FTCLAB_MPI})
set_tests_properties(urdf_cli_test PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
# SIMD lanes end to end: --version and /health, FTCLAB_SIMD, rows equal on every target, thread count, rank count and --replay.
add_test(NAME simd_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simd_test.sh $<TARGET_FILE:ftclab> ${FTCLAB_MPI})
set_tests_properties(simd_cli_test PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
# Subset and importance estimators through ftclab mc: levels in the rows, thread counts, replay from the rows, refusals.
add_test(NAME reliability_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reliability_test.sh $<TARGET_FILE:ftclab>)
add_test(NAME mc_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc_test.sh $<TARGET_FILE:ftclab>
                                   ${PROJECT_SOURCE_DIR}/examples)
# `ftclab report` of every result folder kind and GET /api/v1/jobs/{id}/report.html:
# the filled, escaped data element and the refusals (the page renders it in web_report_e2e).
# Skipped (77) in a build without node, which has no results page and so no template.
add_test(NAME report_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_test.sh $<TARGET_FILE:ftclab>
                                      ${PROJECT_BINARY_DIR}/web/dist ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(report_cli_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# Whole faulted closed-loop runs on URDF robots (the 7-joint arm, the KUKA KR5
# and Barrett WAM of examples/robots/real, both on a bus with fixed side
# branches) against an independent reference: Orocos KDL (python3-pykdl) and
# SciPy's DOP853, and RK4's fourth order through the fault events. Release
# only (FTCLAB_RELEASE_ONLY_TESTS): the spatial plant, the URDF reader and the
# fault events run under the sanitizers in urdf_cli_test, fault_events_test and
# spatial_dynamics_test.
if(NOT (FTCLAB_SANITIZE AND kdl_reference_test IN_LIST FTCLAB_RELEASE_ONLY_TESTS))
  add_test(NAME kdl_reference_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference/kdl_reference_test.sh
                                           $<TARGET_FILE:ftclab> ${PROJECT_SOURCE_DIR}/examples)
  set_tests_properties(kdl_reference_test PROPERTIES TIMEOUT 300)
endif()
# ftclab's subset simulation against OpenTURNS' SubsetSampling on the same analytic limit states.
add_test(NAME reliability_reference_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference/reliability_reference_test.sh
                                              $<TARGET_FILE:reliability_test>)
# ftclab's Sobol' indices recomputed by OpenTURNS (python3-openturns) from
# sobol_test's own Ishigami and G-function designs and model values.
# The Python client (clients/python) against a real server, from the tree and
# installed offline into a virtual environment.
if(NOT (FTCLAB_SANITIZE AND python_client_test IN_LIST FTCLAB_RELEASE_ONLY_TESTS))
  add_test(NAME python_client_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/python_client_test.sh
                                           $<TARGET_FILE:ftclab> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_client_test PROPERTIES TIMEOUT 600)
endif()
add_test(NAME sobol_reference_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference/sobol_reference_test.sh
                                         $<TARGET_FILE:sobol_test>)

# The job service (server/): in-process tests against a real server on an
# ephemeral loopback port and a real SQLite store in a temporary folder.
foreach(test server_store_test server_api_test server_input_test server_load_test server_hostile_test
             server_report_test memory_estimate_test)
  if(FTCLAB_SANITIZE AND test IN_LIST FTCLAB_RELEASE_ONLY_TESTS)
    continue()
  endif()
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE ftclab::server ftclab::montecarlo GTest::gtest_main
                                        PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads)
  target_compile_definitions(${test} PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  add_test(NAME ${test} COMMAND ${test})
endforeach()
set_tests_properties(server_load_test PROPERTIES LABELS load TIMEOUT 600)
# The same, with the store's writes failing on demand (a VFS over SQLite's own).
add_executable(server_store_errors_test server_store_errors_test.cpp failing_vfs.cpp)
target_link_libraries(server_store_errors_test PRIVATE ftclab::server ftclab::montecarlo GTest::gtest_main
                                                       PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads)
add_test(NAME server_store_errors_test COMMAND server_store_errors_test)
# `ftclab serve` as a process: kill -9 in the middle of a campaign, restart,
# and compare with `ftclab mc` on the same spec.
add_test(NAME server_crash_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/crash_test.sh $<TARGET_FILE:ftclab>)
set_tests_properties(server_crash_test PROPERTIES TIMEOUT 600)
# The same for a subset-simulation campaign: it resumes from its stored rows.
if(NOT (FTCLAB_SANITIZE AND server_reliability_crash_test IN_LIST FTCLAB_RELEASE_ONLY_TESTS))
  add_test(NAME server_reliability_crash_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/reliability_crash_test.sh
                                                     $<TARGET_FILE:ftclab>)
  set_tests_properties(server_reliability_crash_test PROPERTIES TIMEOUT 600)
endif()
# `ftclab serve --executor slurm` against a real single-node Slurm that the
# test starts and stops (scripts/slurm-cluster): rows, progress, cancel,
# kill -9 and re-attach, retries, failure reasons.
add_test(NAME server_slurm_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/slurm_test.sh $<TARGET_FILE:ftclab>)
set_tests_properties(server_slurm_test PROPERTIES TIMEOUT 900 RESOURCE_LOCK slurm)
# Damaged stores refused or reported; store check and backup beside a running server; read-only media.
add_test(NAME server_store_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/store_test.sh $<TARGET_FILE:ftclab>)
set_tests_properties(server_store_cli_test PROPERTIES TIMEOUT 600)
# A campaign on a full disk (the file-size limit; a full tmpfs where mounting is allowed): storage_full.
add_test(NAME server_disk_full_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/disk_full_test.sh $<TARGET_FILE:ftclab>)
set_tests_properties(server_disk_full_test PROPERTIES TIMEOUT 300)
# docs/api.md's curl examples, run against a fresh `ftclab serve`.
if(NOT (FTCLAB_SANITIZE AND server_api_doc_test IN_LIST FTCLAB_RELEASE_ONLY_TESTS))
  add_test(NAME server_api_doc_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/api_doc_test.sh $<TARGET_FILE:ftclab>
                                            ${PROJECT_SOURCE_DIR}/docs/api.md ${PROJECT_SOURCE_DIR})
  set_tests_properties(server_api_doc_test PROPERTIES TIMEOUT 600)
endif()

# The optimizer: NLopt engine, specs, tune and falsify (each links ftclab::optimizer).
foreach(test optimizer_aggregate_test optimizer_compare_test optimizer_compare_pareto_test optimizer_falsify_test optimizer_nlopt_names_test optimizer_pareto_test optimizer_robust_test optimizer_search_test optimizer_tune_spec_test optimizer_tune_test)
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE ftclab::optimizer GTest::gtest_main)
  add_test(NAME ${test} COMMAND ${test})
endforeach()
foreach(test optimizer_aggregate_test optimizer_tune_spec_test)
  target_compile_definitions(${test} PRIVATE FTCLAB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endforeach()

# Runaway work from the CLI: streamed traces, campaign memory, SIGINT/SIGTERM inside one simulation.
add_test(NAME cli_runaway_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/runaway_test.sh $<TARGET_FILE:ftclab>)
set_tests_properties(cli_runaway_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# ftclab tune and ftclab falsify end to end: outputs, errors with paths, determinism, SIGINT, replay.
add_test(NAME optimizer_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/optimizer_test.sh $<TARGET_FILE:ftclab>
                                         ${PROJECT_SOURCE_DIR}/examples)

# Campaigns beyond one process: ranks played by threads, shard files and their merge.
add_executable(distributed_test distributed_test.cpp)
target_link_libraries(distributed_test PRIVATE ftclab::distributed ftclab::optimizer GTest::gtest_main Threads::Threads)
add_test(NAME distributed_test COMMAND distributed_test)
# ftclab mc --shard and ftclab merge end to end; with MPI, mpirun -np 2 mc and
# tune against one process. OpenMPI keeps memory until exit: no leak check.
add_test(NAME distributed_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/distributed_test.sh $<TARGET_FILE:ftclab>
                                           ${PROJECT_SOURCE_DIR}/examples ${FTCLAB_MPI} $<TARGET_FILE:adaptive_smc>)
set_tests_properties(distributed_cli_test PROPERTIES TIMEOUT 600
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# Controller plugins (include/ftclab/controller_plugin.h): a test plugin that
# re-implements CTC and a stateful law through the ABI, and broken variants of
# it for every refusal of the loader.
enable_language(C)
foreach(variant good HIDDEN_VISIBILITY BAD_ABI BAD_NAME_CLASH BAD_NAME_CHARS BAD_GAIN_RANGE BAD_GAIN_DEFAULT BAD_NULL_COMPUTE
                BAD_NO_SYMBOL BAD_STATE_SIZE BAD_GAIN_COUNT BAD_GAIN_NULL_NAME BAD_GAIN_DUPLICATE BAD_GAIN_NAN_DEFAULT
                BAD_GAIN_NAN_RANGE)
  add_library(test_plugin_${variant} MODULE plugins/ctc_plugin.c)
  target_link_libraries(test_plugin_${variant} PRIVATE ftclab::controller_plugin)
  if(NOT variant STREQUAL "good")
    target_compile_definitions(test_plugin_${variant} PRIVATE ${variant})
  endif()
  list(APPEND FTCLAB_TEST_PLUGIN_PATHS "FTCLAB_PLUGIN_${variant}=\"$<TARGET_FILE:test_plugin_${variant}>\"")
  if(variant STREQUAL "HIDDEN_VISIBILITY")  # every symbol hidden but the one the header marks
    target_compile_options(test_plugin_${variant} PRIVATE -fvisibility=hidden)
  endif()
  list(APPEND FTCLAB_TEST_PLUGIN_TARGETS test_plugin_${variant})
endforeach()
add_executable(plugin_test plugin_test.cpp)
target_link_libraries(plugin_test PRIVATE ftclab::montecarlo GTest::gtest_main)
# A file that exists and is no shared library: this test's own source, by its
# absolute path (__FILE__ is relative to the build folder under Ninja).
target_compile_definitions(plugin_test PRIVATE ${FTCLAB_TEST_PLUGIN_PATHS}
                                               FTCLAB_NOT_A_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.cpp")
add_dependencies(plugin_test ${FTCLAB_TEST_PLUGIN_TARGETS})
add_test(NAME plugin_test COMMAND plugin_test)
# Plugin laws in lanes and their time-step loop.
foreach(test lanes_test allocation_test)
  if(TARGET ${test})
    target_compile_definitions(${test} PRIVATE ${FTCLAB_TEST_PLUGIN_PATHS})
    add_dependencies(${test} test_plugin_good)
  endif()
endforeach()

# The wide-instruction-set lane kernels share no weak symbol with the portable code.
if(TARGET ftclab_lanes_avx512)
  add_test(NAME simd_isolation_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simd_isolation_test.sh
                   "$<TARGET_OBJECTS:ftclab_lanes_avx2>:avx2" "$<TARGET_OBJECTS:ftclab_lanes_avx512>:avx512bw")
endif()

# ctest -j starts the costliest tests first (COST), so that a long test does
# not start last and leave one core idle; figures are the seconds each took in
# the Release build (docs/testing.md). Without them a clean build, which has no
# cost data of earlier runs, starts tests in the order above.
foreach(cost_and_test 30:server_slurm_test 20:server_api_test 20:kdl_reference_test 15:server_crash_test 13:server_reliability_crash_test
                      15:distributed_cli_test 13:cli_runaway_test 12:optimizer_cli_test 10:server_load_test
                      10:urdf_cli_test 8:schema_cli_test 7:allocation_test 7:python_client_test 6:server_hostile_test)
  string(REPLACE ":" ";" pair ${cost_and_test})
  list(GET pair 0 cost)
  list(GET pair 1 test)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST ${cost})
  endif()
endforeach()

# Every test executable reads the tests' precompiled headers (cmake/precompiled_headers.cmake).
get_property(ftclab_test_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(target ${ftclab_test_targets})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    ftclab_use_pch(${target} TESTS)
  endif()
endforeach()
