# What the two bare-metal toolchain files share (arm-none-eabi-cortex-m4f.cmake,
# arm-none-eabi-cortex-m3.cmake): each sets CMAKE_SYSTEM_PROCESSOR and
# UNTANGLE_CPU_FLAGS, then includes this. The flags are the ones the board images were measured with.
set(CMAKE_SYSTEM_NAME Generic)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_NM arm-none-eabi-nm)
set(CMAKE_OBJDUMP arm-none-eabi-objdump)
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size tool")

# A bare-metal toolchain cannot link a test executable without a startup file.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_FLAGS_INIT "${UNTANGLE_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno")
# -Wno-psabi: GCC notes that passing a small struct (the fixed-point scalar)
# by value changed ABI in GCC 7.1; everything here is built by one compiler.
set(CMAKE_CXX_FLAGS_INIT "${UNTANGLE_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -Wno-psabi")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")
# -O2, not -Os: with Eigen, -Os ran ten times more instructions (measured).
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")

add_compile_definitions(EIGEN_NO_MALLOC)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen is header-only and architecture-independent: use the host's copy.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package")
