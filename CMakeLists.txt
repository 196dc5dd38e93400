cmake_minimum_required(VERSION 3.25)
project(ftclab VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)  # install layout: bin/, include/, lib/cmake/ftclab, share/ftclab/web

# Off by default: a binary built on a login node must run on every node of a
# cluster. The lane kernels pick their instruction set at run time
# (core/simd/simd_target.hpp) whatever this says.
option(FTCLAB_NATIVE "Compile for the building machine's CPU (-march=native)" OFF)
option(FTCLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(FTCLAB_BUILD_TESTS "Build the tests" ON)
option(FTCLAB_BUILD_BENCH "Build the benchmarks" ON)
# The libFuzzer harnesses of tests/fuzz (docs/fuzzing.md): clang only. Alone,
# the harnesses and the libraries they need, built with
# -fsanitize=fuzzer-no-link,address,undefined and nothing else (no CLI, tests,
# benchmarks, page or MPI). With FTCLAB_SANITIZE, everything else too, in the
# same sanitized build: scripts/test compiles the libraries once for both the
# fuzzing and the sanitizer tests (docs/testing.md).
option(FTCLAB_FUZZ "Build the libFuzzer harnesses (tests/fuzz; needs clang++); alone, only them" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# No multiply-add contraction anywhere: a lone run and its SIMD lane must do
# the same roundings (core/simd/lane_ops.hpp), and -march=native must not
# change results.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
# GCC 12 reports Eigen's fixed-size AVX-512 packet code as out of bounds or
# uninitialised (false positives, known upstream); the sanitizer build checks
# the real thing.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-array-bounds -Wno-stringop-overread -Wno-maybe-uninitialized)
endif()
if(FTCLAB_NATIVE)
  # C++ only: the C of plugins (tests/plugins, examples/plugins) is built as a
  # plugin author would build it, portable and without it.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
if(FTCLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FTCLAB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT FTCLAB_SANITIZE)
    set(FTCLAB_MPI OFF CACHE BOOL "" FORCE)
  endif()
  # -O1 and line tables only, as OSS-Fuzz builds: quicker to compile, and
  # stack traces still name lines. Configure with CMAKE_BUILD_TYPE=Debug to
  # keep asserts on (these options come after the build type's). Code built
  # with fuzzer-no-link also links into programs that are no fuzzer (the
  # sanitizer runtime has the coverage hooks).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
elseif(FTCLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only parts: Random (sobol), Math
# NLopt for optimizer/. Debian's libnlopt-cxx-dev (the build with the C++
# algorithms StoGO and AGS, target NLopt::nlopt_cxx) puts its config under
# cmake/nlopt_cxx, beside libnlopt-dev's C-only one (NLopt::nlopt) under
# cmake/nlopt; prefer it. NLOPT_LIBRARIES names whichever target was found.
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
# pagmo2 for optimizer/'s multi-objective tuning (Debian libpagmo-dev 2.18,
# which pulls in Boost.Serialization and TBB; its config is "pagmo", its
# target Pagmo::pagmo). Only optimizer/ links it.
find_package(pagmo 2.18 REQUIRED CONFIG)
# The job service: SQLite (CMake's FindSQLite3: SQLite::SQLite3), Debian's
# cpp-httplib (a compiled library with a pkg-config file that carries the
# CPPHTTPLIB_*_SUPPORT definitions its header's class layouts depend on).
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# MPI for campaigns across machines (docs/distributed.md): on when found.
if(NOT FTCLAB_FUZZ OR FTCLAB_SANITIZE)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
option(FTCLAB_MPI "Build the MPI backend of ftclab mc and ftclab tune" ${MPI_CXX_FOUND})
if(FTCLAB_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "FTCLAB_MPI is ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
endif()
message(STATUS "ftclab: MPI backend ${FTCLAB_MPI}")
# Spatial robots from URDF, read with TinyXML-2 (Debian libtinyxml2-dev; why
# not urdfdom: core/model/urdf_robot.cpp).
find_package(tinyxml2 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

include(cmake/precompiled_headers.cmake)
add_subdirectory(core)
add_subdirectory(optimizer)
add_subdirectory(server)  # after optimizer/ once it exists: the server links it
if(FTCLAB_FUZZ)
  add_subdirectory(tests/fuzz)
  if(NOT FTCLAB_SANITIZE)
    return()
  endif()
endif()
add_subdirectory(cli)

# The controller plugin ABI (include/ftclab/controller_plugin.h, docs/plugins.md)
# as an interface target, installed with the executable and the page as a CMake
# package: plugin authors build with find_package(ftclab) against an installed
# ftclab (examples/plugins), and ftclab's own build uses the same target.
include(CMakePackageConfigHelpers)
add_library(ftclab_controller_plugin INTERFACE)
add_library(ftclab::controller_plugin ALIAS ftclab_controller_plugin)
set_target_properties(ftclab_controller_plugin PROPERTIES EXPORT_NAME controller_plugin)
target_include_directories(ftclab_controller_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS ftclab EXPORT ftclabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ftclab_controller_plugin EXPORT ftclabTargets)
install(DIRECTORY include/ftclab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ftclab_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ftclab)
install(EXPORT ftclabTargets NAMESPACE ftclab:: DESTINATION ${ftclab_package_dir})
configure_package_config_file(cmake/ftclabConfig.cmake.in ${PROJECT_BINARY_DIR}/ftclabConfig.cmake
                              INSTALL_DESTINATION ${ftclab_package_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ftclabConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ftclabConfig.cmake ${PROJECT_BINARY_DIR}/ftclabConfigVersion.cmake
        DESTINATION ${ftclab_package_dir})
add_subdirectory(examples/plugins)

if(FTCLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The results page served by ftclab serve (node + npm), and its browser tests.
add_subdirectory(web)
if(FTCLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
