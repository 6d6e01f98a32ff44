# hal: hardware-abstraction interfaces and the planner-link codec (framing,
# CRC, wire format, stream receiver). Core code: no heap, no exceptions, no
# libm; builds for the host and for Cortex-M4F.
add_library(untangle_hal STATIC
  src/crc32.cpp
  src/cobs.cpp
  src/quantise.cpp
  src/link_codec.cpp
  src/link_receiver.cpp)
add_library(untangle::hal ALIAS untangle_hal)
target_include_directories(untangle_hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
untangle_core_flags(untangle_hal)
# The codec's field-by-field (de)serialisation is straight-line code run once
# per frame, not per leg: on the boards it is built for size (about 1.5 KB of
# the image's text), the per-leg path stays at -O2.
if(CMAKE_CROSSCOMPILING)
  set_source_files_properties(src/link_codec.cpp PROPERTIES COMPILE_OPTIONS "-Os")
endif()
