# Every law under controllers/ is built: a new law needs no line here.
file(GLOB FTCLAB_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/controllers/*.cpp)
add_library(ftclab_core STATIC
  ${FTCLAB_CONTROLLER_SOURCES}
  faults/actuator_faults.cpp
  loop/driver_lane_kernels_scalar.cpp
  loop/lane_kernels.cpp
  loop/lane_kernels_scalar.cpp
  loop/lane_simulate.cpp
  loop/simulate.cpp
  loop/spatial_lane_kernels_scalar.cpp
  model/robot_geometry.cpp
  model/robot_model.cpp
  model/robot_params.cpp
  model/urdf_robot.cpp
  plugins/plugin_loader.cpp
  reproduce/paper.cpp
  scenario/scenario.cpp
  scenario/field_schema.cpp
  scenario/scenario_fields.cpp
  scenario/scenario_json.cpp
  scenario/scenario_setters.cpp
  scenario/scenario_schema.cpp
  simd/simd_target.cpp
  sim/metrics.cpp
  sim/registry_document.cpp
  sim/trace.cpp
  util/atomic_file.cpp
  util/json_file.cpp
  util/json_parse.cpp
  util/json_reader.cpp
  util/document_fields.cpp
  util/value_range.cpp
)
add_library(ftclab::core ALIAS ftclab_core)
ftclab_use_pch(ftclab_core)
target_include_directories(ftclab_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ftclab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                  PRIVATE ${CMAKE_DL_LIBS} tinyxml2::tinyxml2)
# Eigen's packet code on 2- and 3-vectors costs more than it saves (partial
# stores then packed reloads stall store forwarding): scalar code is ~40%
# faster per stage (docs/performance.md). PUBLIC, so that every translation
# unit sees the same Eigen types.
target_compile_definitions(ftclab_core PUBLIC EIGEN_DONT_VECTORIZE)

# The SIMD lane kernels, one file per x86 instruction set, each compiled with
# that set's flags only (the rest of the build stays portable) and called
# only on a CPU that has it (simd/simd_target.cpp, loop/lane_kernels.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
  set(FTCLAB_LANE_FLAGS_sse2 "")
  set(FTCLAB_LANE_FLAGS_avx2 -mavx2)
  # GCC 12 reports its own _mm512_undefined_* as uninitialised (a false positive).
  set(FTCLAB_LANE_FLAGS_avx512 -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl
      $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>)
  foreach(target sse2 avx2 avx512)
    add_library(ftclab_lanes_${target} OBJECT loop/lane_kernels_${target}.cpp loop/spatial_lane_kernels_${target}.cpp
                                            loop/driver_lane_kernels_${target}.cpp)
    target_include_directories(ftclab_lanes_${target} PRIVATE ${PROJECT_SOURCE_DIR} ${XSIMD_INCLUDE_DIR})
    target_link_libraries(ftclab_lanes_${target} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
    target_compile_definitions(ftclab_lanes_${target} PRIVATE EIGEN_DONT_VECTORIZE)
    target_compile_options(ftclab_lanes_${target} PRIVATE ${FTCLAB_LANE_FLAGS_${target}})
    target_sources(ftclab_core PRIVATE $<TARGET_OBJECTS:ftclab_lanes_${target}>)
  endforeach()
  target_compile_definitions(ftclab_core PRIVATE FTCLAB_LANES_X86)
endif()
# Sanitizer and fuzzing builds: the lane kernels without forced inlining and
# with line tables only (-g1), which is all a sanitizer report needs; with
# both, one kernel file took over ten minutes to compile.
if(FTCLAB_SANITIZE OR FTCLAB_FUZZ)
  target_compile_definitions(ftclab_core PRIVATE FTCLAB_LANES_NO_FORCED_INLINE)
  set_source_files_properties(loop/lane_kernels_scalar.cpp loop/lane_simulate.cpp loop/spatial_lane_kernels_scalar.cpp
                              loop/driver_lane_kernels_scalar.cpp
                              PROPERTIES COMPILE_OPTIONS -g1)
  foreach(target sse2 avx2 avx512)
    if(TARGET ftclab_lanes_${target})
      target_compile_definitions(ftclab_lanes_${target} PRIVATE FTCLAB_LANES_NO_FORCED_INLINE)
      target_compile_options(ftclab_lanes_${target} PRIVATE -g1)
    endif()
  endforeach()
endif()

# The Monte-Carlo engine: its own target so that only it is built with OpenMP
# (a PRIVATE dependency: the runtime is linked into whatever uses it).
add_library(ftclab_montecarlo STATIC
  montecarlo/campaign_fields.cpp
  montecarlo/campaign_schema.cpp
  montecarlo/campaign_spec.cpp
  montecarlo/dispersion.cpp
  montecarlo/results.cpp
  montecarlo/runner.cpp
  montecarlo/sample_builder.cpp
  montecarlo/sample_codec.cpp
  montecarlo/sample_rows.cpp
  montecarlo/sampling.cpp
  montecarlo/reliability.cpp
  montecarlo/reliability_campaign.cpp
  montecarlo/sobol.cpp
  montecarlo/statistics.cpp
)
add_library(ftclab::montecarlo ALIAS ftclab_montecarlo)
# No precompiled headers here: -fopenmp defines _OPENMP, which Eigen tests, so
# GCC would refuse the shared ones (-Winvalid-pch) and read the headers as text.
target_link_libraries(ftclab_montecarlo PUBLIC ftclab::core Boost::headers PRIVATE OpenMP::OpenMP_CXX)

# Campaigns beyond one process: shard files and their merge (always), the MPI
# ranks (with FTCLAB_MPI; FTCLAB_WITH_MPI tells the users).
add_library(ftclab_distributed STATIC distributed/shard_files.cpp)
add_library(ftclab::distributed ALIAS ftclab_distributed)
ftclab_use_pch(ftclab_distributed)
target_link_libraries(ftclab_distributed PUBLIC ftclab::montecarlo)
if(FTCLAB_MPI)
  target_sources(ftclab_distributed PRIVATE distributed/mpi_ranks.cpp)
  target_link_libraries(ftclab_distributed PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ftclab_distributed PUBLIC FTCLAB_WITH_MPI)
endif()
