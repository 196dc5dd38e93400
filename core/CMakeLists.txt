add_library(ftclab_core
  controllers/aftc.cpp
  controllers/ctc.cpp
  controllers/factory.cpp
  controllers/ntsmc.cpp
  faults/actuator_faults.cpp
  model/robot_model.cpp
  reproduce/paper.cpp
  scenario/scenario.cpp
  scenario/scenario_json.cpp
  sim/metrics.cpp
  sim/simulate.cpp
  sim/trace.cpp
  util/atomic_file.cpp
)
add_library(ftclab::core ALIAS ftclab_core)
target_include_directories(ftclab_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ftclab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen's packet code on 2- and 3-vectors costs more than it saves (partial
# stores then packed reloads stall store forwarding): scalar code is ~40%
# faster per stage (docs/performance.md). PUBLIC, so that every translation
# unit sees the same Eigen types.
target_compile_definitions(ftclab_core PUBLIC EIGEN_DONT_VECTORIZE)

# The Monte-Carlo engine: its own target so that only it is built with OpenMP
# (a PRIVATE dependency: the runtime is linked into whatever uses it).
add_library(ftclab_montecarlo
  montecarlo/campaign_spec.cpp
  montecarlo/dispersion.cpp
  montecarlo/results.cpp
  montecarlo/runner.cpp
  montecarlo/sampling.cpp
  montecarlo/statistics.cpp
)
add_library(ftclab::montecarlo ALIAS ftclab_montecarlo)
target_link_libraries(ftclab_montecarlo PUBLIC ftclab::core Boost::headers PRIVATE OpenMP::OpenMP_CXX)
