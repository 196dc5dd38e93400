# Precompiled headers (FTCLAB_PCH; GCC and clang): Eigen, nlohmann/json and
# the standard library headers that nearly every translation unit includes,
# and GoogleTest for the tests, parsed once per build instead of once per file
# (docs/testing.md measures the saving). Two small targets own the headers;
# every other target reuses theirs (REUSE_FROM), which both compilers accept
# because all of them are compiled with the same options. With GCC,
# -Winvalid-pch names any file that cannot use them (GCC then reads the
# headers as text: slower, never wrong); clang refuses a mismatch outright.
option(FTCLAB_PCH "Precompile the heaviest headers" ON)
set(FTCLAB_PCH_ACTIVE OFF)
if(FTCLAB_PCH AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(FTCLAB_PCH_ACTIVE ON)
endif()

# What ccache needs to cache compiles that read a precompiled header
# (scripts/ccache-env sets the matching sloppiness): GCC's -fpch-preprocess,
# clang's precompiled header without its build time stamp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(FTCLAB_PCH_FLAGS -Winvalid-pch -fpch-preprocess)
else()
  set(FTCLAB_PCH_FLAGS -Xclang -fno-pch-timestamp)
endif()
set(FTCLAB_PCH_HEADERS <algorithm> <cmath> <functional> <map> <memory> <optional> <stdexcept> <string>
                       <string_view> <vector> <Eigen/Dense> <nlohmann/json.hpp>)

# The owners: one for the libraries and the command, one for the tests.
if(FTCLAB_PCH_ACTIVE)
  file(WRITE ${CMAKE_BINARY_DIR}/ftclab_pch.cpp "// Owns the precompiled headers (cmake/precompiled_headers.cmake).\n")
  add_library(ftclab_pch OBJECT ${CMAKE_BINARY_DIR}/ftclab_pch.cpp)
  target_link_libraries(ftclab_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_compile_definitions(ftclab_pch PRIVATE EIGEN_DONT_VECTORIZE)
  target_compile_options(ftclab_pch PRIVATE ${FTCLAB_PCH_FLAGS})
  target_precompile_headers(ftclab_pch PRIVATE ${FTCLAB_PCH_HEADERS})
endif()

# ftclab_use_pch(TARGET [TESTS]): TARGET reads the owners' precompiled headers.
function(ftclab_use_pch target)
  if(NOT FTCLAB_PCH_ACTIVE)
    return()
  endif()
  set(owner ftclab_pch)
  if("TESTS" IN_LIST ARGN)
    set(owner ftclab_test_pch)
    if(NOT TARGET ftclab_test_pch)
      file(WRITE ${CMAKE_BINARY_DIR}/ftclab_test_pch.cpp "// Owns the tests' precompiled headers (cmake/precompiled_headers.cmake).\n")
      add_library(ftclab_test_pch OBJECT ${CMAKE_BINARY_DIR}/ftclab_test_pch.cpp)
      target_link_libraries(ftclab_test_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json GTest::gtest)
      target_compile_definitions(ftclab_test_pch PRIVATE EIGEN_DONT_VECTORIZE)
      target_compile_options(ftclab_test_pch PRIVATE ${FTCLAB_PCH_FLAGS})
      target_precompile_headers(ftclab_test_pch PRIVATE ${FTCLAB_PCH_HEADERS} <gtest/gtest.h>)
    endif()
  endif()
  target_precompile_headers(${target} REUSE_FROM ${owner})
  target_compile_options(${target} PRIVATE ${FTCLAB_PCH_FLAGS})
endfunction()
