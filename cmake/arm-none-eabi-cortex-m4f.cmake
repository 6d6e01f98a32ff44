# Toolchain file: bare-metal Cortex-M4F (single-precision FPU), as on QEMU's
# mps2-an386 and on STM32F4-class motor boards. The float images.
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(UNTANGLE_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
