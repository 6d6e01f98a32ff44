# The installed package as a consumer sees it (cmake/UntangleInstall.cmake,
# examples/consumer, docs/INSTALL.md):
#   install.HostConsumer  cmake --install of this build into a temporary prefix;
#                         examples/consumer configured (find_package(untangle 0.2)),
#                         built and run against it; its compile command carries
#                         -ffp-contract=off, -DEIGEN_DONT_VECTORIZE, -DEIGEN_MPL2_ONLY
#                         (and main.cpp's static_assert holds); untangle.pc gives
#                         the same flags and builds the consumer by hand too.
#                         examples/planner_serial is built against the installed
#                         untangle::planner_link (and bin/untangle_link_decode is there).
#   install.CortexM4FConsumer  the same example cross-built (cmake/arm-none-eabi-
#                         cortex-m4f.cmake) against a cross install of the
#                         Cortex-M4F build (UNTANGLE_CROSS_BUILD_DIR): compiles and links;
#                         then examples/port_stm32g4, the out-of-tree port and its
#                         board image: links for 512 KB flash / 128 KB RAM, no heap;
#                         and examples/c_api, the C example, links with no heap.
#   install.CortexM3Consumer   the example against a cross install of the Cortex-M3
#                         build (UNTANGLE_CROSS_M3_BUILD_DIR), in Q20: links, no heap,
#                         no soft-float helper.
find_program(UNTANGLE_PKG_CONFIG pkg-config)
add_test(NAME install.HostConsumer
  COMMAND ${CMAKE_COMMAND} -D BUILD=${PROJECT_BINARY_DIR} -D SRC=${PROJECT_SOURCE_DIR}/examples/consumer
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/host -D CXX=${CMAKE_CXX_COMPILER}
          -D PKG_CONFIG=${UNTANGLE_PKG_CONFIG} -D GENERATOR=${CMAKE_GENERATOR}
          -D PLANNER_SRC=${PROJECT_SOURCE_DIR}/examples/planner_serial
          # This build's own compiler and linker flags (the sanitizer preset's
          # -fsanitize): its installed libraries need them in the consumer too.
          "-DHOST_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DHOST_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

set(UNTANGLE_CROSS_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/cortex-m4f"
    CACHE PATH "the Cortex-M4F build (make cross / make firmware) that install.CortexM4FConsumer installs")
add_test(NAME install.CortexM4FConsumer
  COMMAND ${CMAKE_COMMAND} -D BUILD=${UNTANGLE_CROSS_BUILD_DIR} -D SRC=${PROJECT_SOURCE_DIR}/examples/consumer
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/cortex-m4f
          -D TOOLCHAIN=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi-cortex-m4f.cmake -D GENERATOR=${CMAKE_GENERATOR}
          -D PORT_SRC=${PROJECT_SOURCE_DIR}/examples/port_stm32g4
          -D CAPI_SRC=${PROJECT_SOURCE_DIR}/examples/c_api
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

set(UNTANGLE_CROSS_M3_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/cortex-m3"
    CACHE PATH "the Cortex-M3 build (make cross / make firmware) that install.CortexM3Consumer installs")
add_test(NAME install.CortexM3Consumer
  COMMAND ${CMAKE_COMMAND} -D BUILD=${UNTANGLE_CROSS_M3_BUILD_DIR} -D SRC=${PROJECT_SOURCE_DIR}/examples/consumer
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/cortex-m3
          -D TOOLCHAIN=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi-cortex-m3.cmake -D GENERATOR=${CMAKE_GENERATOR}
          -D FLOAT_FREE=ON
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
# install.SubdirectoryConsumer: untangle taken with add_subdirectory by a project
# that has a `hal` target of its own (tests/install/subdirectory): configures,
# builds and runs the consumer, whose compile command carries the flags.
add_test(NAME install.SubdirectoryConsumer
  COMMAND ${CMAKE_COMMAND} -D SRC=${PROJECT_SOURCE_DIR} -D WORK=${CMAKE_CURRENT_BINARY_DIR}/subdirectory
          -D GENERATOR=${CMAKE_GENERATOR}
          "-DHOST_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DHOST_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory/subdirectory_test.cmake)
set_tests_properties(install.HostConsumer install.CortexM4FConsumer install.CortexM3Consumer
                     install.SubdirectoryConsumer PROPERTIES TIMEOUT 300)
