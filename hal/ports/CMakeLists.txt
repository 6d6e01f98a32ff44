# HAL ports. UNTANGLE_HAL_PORT picks the one `hal_port` links to; the other
# host-buildable ports stay available as untangle_hal_port_<name> (tests use them).
#   host      sim_host and host tests: the simulator owns time
#   emulated  QEMU mps2-an386 (Cortex-M4F): SysTick, CMSDK watchdog, semihosting
#   null      does nothing (a build check, and the base for a new port)
if(CMAKE_CROSSCOMPILING)
  set(_default_port emulated)
else()
  set(_default_port host)
endif()
set(UNTANGLE_HAL_PORT ${_default_port} CACHE STRING "HAL port: host, emulated or null")
set_property(CACHE UNTANGLE_HAL_PORT PROPERTY STRINGS host emulated null)

add_library(untangle_hal_port_null INTERFACE)
add_library(untangle::hal_port_null ALIAS untangle_hal_port_null)
target_include_directories(untangle_hal_port_null INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/null/include)
target_link_libraries(untangle_hal_port_null INTERFACE untangle::hal)

add_library(untangle_hal_port_host INTERFACE)
add_library(untangle::hal_port_host ALIAS untangle_hal_port_host)
target_include_directories(untangle_hal_port_host INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/host/include)
target_link_libraries(untangle_hal_port_host INTERFACE untangle::hal)

if(CMAKE_CROSSCOMPILING)
  add_library(untangle_hal_port_emulated STATIC emulated/src/emulated_port.cpp emulated/src/semihosting.cpp)
  add_library(untangle::hal_port_emulated ALIAS untangle_hal_port_emulated)
  target_include_directories(untangle_hal_port_emulated PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/emulated/include)
  target_link_libraries(untangle_hal_port_emulated PUBLIC untangle::hal)
  untangle_core_flags(untangle_hal_port_emulated)
  target_compile_options(untangle_hal_port_emulated PRIVATE -fstack-usage -fcallgraph-info=su)
elseif(UNTANGLE_HAL_PORT STREQUAL "emulated")
  message(FATAL_ERROR "UNTANGLE_HAL_PORT=emulated needs the Cortex-M4F toolchain "
                      "(--toolchain cmake/arm-none-eabi-cortex-m4f.cmake)")
endif()

if(NOT TARGET untangle_hal_port_${UNTANGLE_HAL_PORT})
  message(FATAL_ERROR "unknown UNTANGLE_HAL_PORT '${UNTANGLE_HAL_PORT}' (host, emulated, null)")
endif()
add_library(untangle_hal_port INTERFACE)
add_library(untangle::hal_port ALIAS untangle_hal_port)
target_link_libraries(untangle_hal_port INTERFACE untangle::hal_port_${UNTANGLE_HAL_PORT})
message(STATUS "HAL port: ${UNTANGLE_HAL_PORT}")
