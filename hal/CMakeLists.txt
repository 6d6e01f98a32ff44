# hal: hardware-abstraction interfaces and the planner-link codec (framing,
# CRC, wire format, stream receiver). Core code: no heap, no exceptions, no
# libm; builds for the host and for Cortex-M4F.
add_library(hal STATIC
  src/crc32.cpp
  src/cobs.cpp
  src/quantise.cpp
  src/link_codec.cpp
  src/link_receiver.cpp)
target_include_directories(hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
untangle_core_flags(hal)
