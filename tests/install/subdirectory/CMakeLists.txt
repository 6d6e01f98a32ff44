# A firmware project that takes untangle as a subdirectory (a git submodule,
# FetchContent), with a library of its own called `hal`, as many board
# projects have: untangle's targets are prefixed (untangle_hal, aliased
# untangle::hal), so the two do not clash, and linking untangle::firmware
# brings the bit-exactness flags. Configured and built by install.SubdirectoryConsumer.
cmake_minimum_required(VERSION 3.25)
project(untangle_subdirectory_consumer LANGUAGES C CXX)

set(UNTANGLE_SOURCE_DIR "" CACHE PATH "the untangle source tree")
add_subdirectory(${UNTANGLE_SOURCE_DIR} untangle EXCLUDE_FROM_ALL)

add_library(hal STATIC board_hal.cpp)  # the project's own `hal`
add_executable(untangle_consumer ${UNTANGLE_SOURCE_DIR}/examples/consumer/main.cpp)
target_link_libraries(untangle_consumer PRIVATE untangle::firmware hal)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
