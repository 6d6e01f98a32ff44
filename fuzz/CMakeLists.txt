# libFuzzer targets (fuzz/README.md). A standalone project, configured on its
# own with clang (the main build is g++ and is not touched):
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz -j2
# or simply `make fuzz`. The core sources are compiled here directly, with
# the core's bit-exact flags (cmake/CoreFlags.cmake) and the sanitizers.
cmake_minimum_required(VERSION 3.16)
project(untangle_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()

get_filename_component(UNTANGLE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
find_path(EIGEN3_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3 REQUIRED)

set(FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The core, once, instrumented for coverage but without libFuzzer's main.
add_library(untangle_fuzz_core STATIC
  ${UNTANGLE_ROOT}/hal/src/cobs.cpp
  ${UNTANGLE_ROOT}/hal/src/crc32.cpp
  ${UNTANGLE_ROOT}/hal/src/quantise.cpp
  ${UNTANGLE_ROOT}/hal/src/link_codec.cpp
  ${UNTANGLE_ROOT}/hal/src/link_receiver.cpp
  ${UNTANGLE_ROOT}/leg_model/src/leg_model.cpp
  ${UNTANGLE_ROOT}/observer/src/observer.cpp
  ${UNTANGLE_ROOT}/reaction/src/reaction.cpp
  ${UNTANGLE_ROOT}/firmware/src/board_core.cpp)
target_include_directories(untangle_fuzz_core PUBLIC
  ${UNTANGLE_ROOT}/hal/include
  ${UNTANGLE_ROOT}/leg_model/include
  ${UNTANGLE_ROOT}/observer/include
  ${UNTANGLE_ROOT}/reaction/include
  ${UNTANGLE_ROOT}/firmware/include
  ${UNTANGLE_ROOT}/firmware/target)
target_include_directories(untangle_fuzz_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(untangle_fuzz_core PUBLIC EIGEN_DONT_VECTORIZE EIGEN_MPL2_ONLY)
target_compile_options(untangle_fuzz_core PUBLIC -ffp-contract=off -fno-math-errno ${FUZZ_SANITIZERS}
  -fsanitize=fuzzer-no-link)
target_link_options(untangle_fuzz_core PUBLIC ${FUZZ_SANITIZERS})

# The replay reader (host side of the replay format; the image reads the same code).
add_library(untangle_fuzz_replay STATIC
  ${UNTANGLE_ROOT}/firmware/src/replay_header.cpp
  ${UNTANGLE_ROOT}/firmware/src/replay_tick.cpp
  ${UNTANGLE_ROOT}/firmware/src/replay_compare.cpp
  ${UNTANGLE_ROOT}/firmware/src/replay_config.cpp)
target_link_libraries(untangle_fuzz_replay PUBLIC untangle_fuzz_core)

# The scenario reader and what its checks call (sim_host's runner, plant and
# obstacles, and the robot-file reader a scenario's `robot: {file: ...}`
# uses), with Debian's yaml-cpp and urdfdom (not instrumented: not ours).
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
add_library(untangle_fuzz_robots STATIC
  ${UNTANGLE_ROOT}/robots/src/robot_file.cpp
  ${UNTANGLE_ROOT}/robots/src/strict_yaml.cpp
  ${UNTANGLE_ROOT}/robots/src/urdf_import.cpp
  ${UNTANGLE_ROOT}/robots/src/check_robot.cpp
  ${UNTANGLE_ROOT}/robots/src/key_text.cpp)
target_include_directories(untangle_fuzz_robots PUBLIC ${UNTANGLE_ROOT}/robots/include PRIVATE ${UNTANGLE_ROOT}/robots/src)
target_include_directories(untangle_fuzz_robots SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(untangle_fuzz_robots PUBLIC untangle_fuzz_core yaml-cpp urdfdom::urdfdom_model ${console_bridge_LIBRARIES})
file(GLOB _fuzz_sim_sources
  ${UNTANGLE_ROOT}/sim_host/plant/src/*.cpp
  ${UNTANGLE_ROOT}/sim_host/obstacles/src/*.cpp
  ${UNTANGLE_ROOT}/sim_host/runner/src/*.cpp)
add_library(untangle_fuzz_sim STATIC ${_fuzz_sim_sources} ${UNTANGLE_ROOT}/firmware/host/replay_writer.cpp)
target_compile_definitions(untangle_fuzz_sim PRIVATE SIM_RUNNER_HAVE_OBSTACLE_FIELD=1)
target_include_directories(untangle_fuzz_sim PUBLIC
  ${UNTANGLE_ROOT}/firmware/host
  ${UNTANGLE_ROOT}/sim_host/plant/include
  ${UNTANGLE_ROOT}/sim_host/obstacles/include
  ${UNTANGLE_ROOT}/sim_host/runner/include)
target_link_libraries(untangle_fuzz_sim PUBLIC untangle_fuzz_replay untangle_fuzz_robots yaml-cpp)

# The planner's capture decoder (planner_link/, host only), over the core's codec.
add_library(untangle_fuzz_planner_link STATIC
  ${UNTANGLE_ROOT}/planner_link/src/capture_decoder.cpp
  ${UNTANGLE_ROOT}/planner_link/src/message_fields.cpp)
target_include_directories(untangle_fuzz_planner_link PUBLIC ${UNTANGLE_ROOT}/planner_link/include)
target_link_libraries(untangle_fuzz_planner_link PUBLIC untangle_fuzz_core)

set(UNTANGLE_FUZZ_TARGETS fuzz_cobs fuzz_link_receiver fuzz_frame_roundtrip fuzz_board_tick fuzz_replay_reader
    fuzz_scenario_reader fuzz_capture_decoder fuzz_robot_file)
foreach(t ${UNTANGLE_FUZZ_TARGETS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE untangle_fuzz_core)
  target_compile_options(${t} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_replay_reader PRIVATE untangle_fuzz_replay)
target_link_libraries(fuzz_scenario_reader PRIVATE untangle_fuzz_sim)
target_link_libraries(fuzz_capture_decoder PRIVATE untangle_fuzz_planner_link)
target_link_libraries(fuzz_robot_file PRIVATE untangle_fuzz_robots)
target_compile_definitions(fuzz_robot_file PRIVATE FUZZ_ROBOTS_DIR="${UNTANGLE_ROOT}/robots")

# Writes the seed corpora (fuzz/corpus/<target>/): valid frames of both
# messages and board tick sequences. Not a fuzz target; run by hand.
add_executable(fuzz_gen_corpus gen_corpus.cpp)
target_link_libraries(fuzz_gen_corpus PRIVATE untangle_fuzz_core)
target_compile_options(fuzz_gen_corpus PRIVATE -Wall -Wextra)
target_link_options(fuzz_gen_corpus PRIVATE -fsanitize=fuzzer-no-link)
