# The C API example as a consumer's own C project, against the installed
# package (docs/C_API.md):
#   cmake -S examples/c_api -B /tmp/c_api -DCMAKE_PREFIX_PATH=/opt/untangle && cmake --build /tmp/c_api
# Cross-built with the Cortex-M4F toolchain file against a cross install it
# must link without a heap (install.CortexM4FConsumer scans it), so there it is
# built with UNTANGLE_EXAMPLE_NO_STDIO: no printf, the exit status is the result.
cmake_minimum_required(VERSION 3.25)
project(untangle_c_api_example LANGUAGES C CXX)

find_package(untangle 0.2 REQUIRED)

add_executable(untangle_c_api_example main.c)
target_link_libraries(untangle_c_api_example PRIVATE untangle::capi)
set_target_properties(untangle_c_api_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(untangle_c_api_example PRIVATE UNTANGLE_EXAMPLE_NO_STDIO)
  set_target_properties(untangle_c_api_example PROPERTIES SUFFIX ".elf")
endif()
