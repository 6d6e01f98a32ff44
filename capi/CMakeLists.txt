# capi: the C API over one board (include/untangle/untangle.h, docs/C_API.md).
# Core code: the same flags as the other core libraries.
add_library(untangle_capi STATIC src/untangle_c.cpp)
add_library(untangle::capi ALIAS untangle_capi)
target_include_directories(untangle_capi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_capi PUBLIC untangle::firmware)
untangle_core_flags(untangle_capi)
