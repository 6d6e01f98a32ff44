# cmake -D SRC=<untangle source> -D WORK=<dir> -D GENERATOR=<g> [-D HOST_CXX_FLAGS=...] -P subdirectory_test.cmake
# Configures tests/install/subdirectory (untangle added with add_subdirectory
# beside the project's own `hal` target), builds and runs the consumer, and
# checks its compile command carries the flags bit-exactness needs.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/../install_steps.cmake)
file(REMOVE_RECURSE "${WORK}")
run("configure" ${CMAKE_COMMAND} -S "${SRC}/tests/install/subdirectory" -B "${WORK}" -G "${GENERATOR}"
    -DUNTANGLE_SOURCE_DIR=${SRC} -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
    "-DCMAKE_CXX_FLAGS=${HOST_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${HOST_LINKER_FLAGS}")
run("build" ${CMAKE_COMMAND} --build "${WORK}" --target untangle_consumer)
run("untangle_consumer" "${WORK}/untangle_consumer")
string(FIND "${run_out}" "link timed out at tick" at)
if(at EQUAL -1)
  message(FATAL_ERROR "unexpected consumer output: ${run_out}")
endif()
file(READ "${WORK}/compile_commands.json" commands)
string(REGEX MATCH "\"command\": \"[^\"]*examples/consumer/main.cpp[^\"]*\"" consumer_command "${commands}")
expect_flags("the consumer's compile command" "${consumer_command}")
message(STATUS "add_subdirectory beside the project's own hal: built, ran, flags present")
