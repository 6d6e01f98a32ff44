# Install and export (docs/INSTALL.md). `cmake --install <build> --prefix P`
# puts under P:
#   include/{hal,leg_model,observer,reaction,firmware}/...   the core headers
#   include/untangle/untangle.h    the C API (docs/C_API.md)
#   lib/libuntangle_{hal,leg_model,observer,reaction,firmware,capi}.a
#   lib/cmake/untangle/untangleConfig.cmake, untangleConfigVersion.cmake,
#       untangleTargets*.cmake     find_package(untangle 0.2): untangle::hal,
#                                  untangle::leg_model, untangle::observer,
#                                  untangle::reaction, untangle::firmware,
#                                  untangle::capi, and from a host build
#                                  untangle::planner_link (include/planner_link/)
#   lib/pkgconfig/untangle.pc      pkg-config --cflags --libs untangle (the board core)
#   lib/pkgconfig/untangle-planner-link.pc   the planner's end of the link (host build only)
#   bin/sim_host, bin/untangle_link_decode   (host build only)
# A host build installs the host libraries, a cross build (cortex-m4f,
# cortex-m3 presets) the cross-built ones. The HAL ports, the replay and
# decision-compare harness, the simulator's libraries, tests and benchmarks
# are not installed. The exported targets carry the bit-exactness flags as
# usage requirements (cmake/CoreFlags.cmake: untangle_bit_exact_flags).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(UNTANGLE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/untangle"
    CACHE STRING "where untangleConfig.cmake goes, relative to the prefix")

# target -> exported name (untangle::<name>) and the include/ tree it ships.
set(_untangle_installed
  untangle_leg_model:leg_model:leg_model
  untangle_observer:observer:observer
  untangle_reaction:reaction:reaction
  untangle_hal:hal:hal
  untangle_firmware:firmware:firmware
  untangle_capi:capi:capi)
# The planner's end of the link (POSIX serial, capture decoder): host builds only.
if(TARGET untangle_planner_link)
  list(APPEND _untangle_installed untangle_planner_link:planner_link:planner_link)
endif()
set(_untangle_targets "")
foreach(entry IN LISTS _untangle_installed)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 tgt)
  list(GET entry 1 export_name)
  list(GET entry 2 dir)
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${tgt} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  list(APPEND _untangle_targets ${tgt})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT untangle_development
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h"
          # hal/ports.hpp needs a board's HAL port (hal_port/port.hpp), which is
          # not installed; decision_compare.hpp belongs to the harness.
          PATTERN "ports.hpp" EXCLUDE
          PATTERN "decision_compare.hpp" EXCLUDE)
endforeach()

install(TARGETS ${_untangle_targets}
  EXPORT untangleTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT untangle_development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT untangle_development
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT untangleTargets
  NAMESPACE untangle::
  DESTINATION ${UNTANGLE_INSTALL_CMAKEDIR}
  COMPONENT untangle_development)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/untangleConfig.cmake.in
  ${PROJECT_BINARY_DIR}/untangleConfig.cmake
  INSTALL_DESTINATION ${UNTANGLE_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/untangleConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/untangleConfig.cmake ${PROJECT_BINARY_DIR}/untangleConfigVersion.cmake
  DESTINATION ${UNTANGLE_INSTALL_CMAKEDIR}
  COMPONENT untangle_development)

# pkg-config: the same flags as the exported targets, spelled out.
set(UNTANGLE_PC_CFLAGS "")
foreach(d IN LISTS UNTANGLE_BIT_EXACT_DEFINITIONS)
  string(APPEND UNTANGLE_PC_CFLAGS " -D${d}")
endforeach()
string(REPLACE ";" " " _opts "${UNTANGLE_BIT_EXACT_OPTIONS}")
string(APPEND UNTANGLE_PC_CFLAGS " ${_opts}")
set(UNTANGLE_PC_LIBS "")
foreach(lib untangle_capi untangle_firmware untangle_reaction untangle_observer untangle_leg_model untangle_hal)
  string(APPEND UNTANGLE_PC_LIBS " -l${lib}")
endforeach()
# prefix relative to the .pc file, so the installed tree can be moved.
file(RELATIVE_PATH UNTANGLE_PC_PREFIX_FROM_PCFILEDIR "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(${PROJECT_SOURCE_DIR}/cmake/untangle.pc.in ${PROJECT_BINARY_DIR}/untangle.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/untangle.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
  COMPONENT untangle_development)
if(TARGET untangle_planner_link)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/untangle-planner-link.pc.in ${PROJECT_BINARY_DIR}/untangle-planner-link.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/untangle-planner-link.pc
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
    COMPONENT untangle_development)
endif()

if(TARGET sim_host)
  install(TARGETS sim_host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT untangle_runtime)
endif()
if(TARGET untangle_link_decode)
  install(TARGETS untangle_link_decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT untangle_runtime)
endif()
