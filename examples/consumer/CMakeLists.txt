# A program outside the untangle tree that uses the installed package:
#   cmake --install build/host-release --prefix /tmp/untangle
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/untangle
#   cmake --build /tmp/consumer && /tmp/consumer/untangle_consumer
# For the Cortex-M4F, against a cross install (cmake --install build/cortex-m4f
# --prefix /tmp/untangle-m4f), with the same toolchain file:
#   cmake -S examples/consumer -B /tmp/consumer-m4f -DCMAKE_PREFIX_PATH=/tmp/untangle-m4f \
#         --toolchain cmake/arm-none-eabi-cortex-m4f.cmake -DCMAKE_BUILD_TYPE=Release
# (see docs/INSTALL.md). Nothing here sets -ffp-contract=off or the Eigen
# defines: they come with untangle::firmware.
cmake_minimum_required(VERSION 3.25)
project(untangle_consumer LANGUAGES C CXX)

find_package(untangle 0.2 REQUIRED)

add_executable(untangle_consumer main.cpp)
target_link_libraries(untangle_consumer PRIVATE untangle::firmware)
# The consumer's own warnings are its own business; the core's -Werror is not
# part of the package's interface.
target_compile_options(untangle_consumer PRIVATE -Wall -Wextra)
if(CMAKE_CROSSCOMPILING)
  # Bare metal: the toolchain file's link flags (newlib-nano, nosys stubs,
  # --gc-sections), no exceptions or RTTI; the image only has to link.
  set_target_properties(untangle_consumer PROPERTIES SUFFIX ".elf")
endif()
