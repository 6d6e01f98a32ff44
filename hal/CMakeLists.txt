add_library(hal INTERFACE)
target_include_directories(hal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
