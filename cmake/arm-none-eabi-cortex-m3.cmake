# Toolchain file: bare-metal Cortex-M3 (ARMv7-M, no FPU), as on QEMU's
# mps2-an385 and on FPU-less STM32F1/F2-class motor boards: the target of the
# fixed-point build (issue 6). Same flags as cmake/arm-none-eabi-cortex-m4f.cmake
# except the CPU: -mfloat-abi=soft and no -mfpu, so any float or double
# operation becomes a call into libgcc's soft-float helpers (__aeabi_fmul, ...),
# which tools/float_free_check.py rejects in images declared float-free.
# newlib-nano's multilib for these flags is thumb/v7-m/nofp
# (`arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb -mfloat-abi=soft -print-multi-directory`).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m3)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_NM arm-none-eabi-nm)
set(CMAKE_OBJDUMP arm-none-eabi-objdump)
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size tool")

# A bare-metal toolchain cannot link a test executable without a startup file.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(UNTANGLE_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${UNTANGLE_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno")
# -Wno-psabi: GCC notes that passing a small struct (the fixed-point scalar)
# by value changed ABI in GCC 7.1; everything here is built by one compiler.
set(CMAKE_CXX_FLAGS_INIT "${UNTANGLE_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -Wno-psabi")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")
# -O2, not -Os, as on the M4F (DESIGN.md section 6).
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")

add_compile_definitions(EIGEN_NO_MALLOC)

# The emulated board these images run on (firmware/target/CMakeLists.txt:
# machine -> linker script, images, QEMU -M). The M4F toolchain leaves it at
# its default, mps2-an386.
set(UNTANGLE_FW_MACHINE mps2-an385 CACHE STRING "QEMU machine of the firmware images (mps2-an386 | mps2-an385)")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen is header-only and architecture-independent: use the host's copy.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package")
