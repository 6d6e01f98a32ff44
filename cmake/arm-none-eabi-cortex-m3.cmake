# Toolchain file: bare-metal Cortex-M3 (ARMv7-M, no FPU), as on QEMU's
# mps2-an385 and on FPU-less STM32F1/F2-class motor boards: the target of the
# fixed-point build (issue 6). -mfloat-abi=soft and no -mfpu, so any float or
# double operation would become a call into libgcc's soft-float helpers
# (__aeabi_fmul, ...), which tools/float_free_check.py rejects in images
# declared float-free. newlib-nano's multilib for these flags is
# thumb/v7-m/nofp (`arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb
# -mfloat-abi=soft -print-multi-directory`).
set(CMAKE_SYSTEM_PROCESSOR cortex-m3)
set(UNTANGLE_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)

# The emulated board these images run on (firmware/target/CMakeLists.txt:
# machine -> linker script, images, QEMU -M). The M4F toolchain leaves it at
# its default, mps2-an386.
set(UNTANGLE_FW_MACHINE mps2-an385 CACHE STRING "QEMU machine of the firmware images (mps2-an386 | mps2-an385)")
