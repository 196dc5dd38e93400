# Example controller plugins (docs/plugins.md). Builds on its own against an
# installed ftclab:
#   cmake -S examples/plugins -B build-plugins -DCMAKE_PREFIX_PATH=<ftclab prefix>
#   cmake --build build-plugins
# and, inside ftclab's own build, against the source tree's header.
cmake_minimum_required(VERSION 3.20)
project(ftclab_example_plugins LANGUAGES C)

if(NOT TARGET ftclab::controller_plugin)
  find_package(ftclab 0.1 REQUIRED)
endif()

add_library(adaptive_smc MODULE adaptive_smc.c)
target_link_libraries(adaptive_smc PRIVATE ftclab::controller_plugin m)  # m: fabs
target_compile_options(adaptive_smc PRIVATE -Wall -Wextra)
