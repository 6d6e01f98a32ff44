# CppUTest suites, one executable per layer, one CTest test per CppUTest group.
find_package(PkgConfig REQUIRED)
# CppUTest's own CMake package is broken on Debian 12: use pkg-config.
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)

# Shared main(): runs CppUTest with its memory-leak detector on.
add_library(test_main STATIC test_main.cpp)
target_link_libraries(test_main PUBLIC PkgConfig::CPPUTEST Eigen3::Eigen)
# Eigen's runtime no-malloc guard is available to every suite (see no_heap.hpp).
target_compile_definitions(test_main PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# CppUTest and Eigen headers are third-party: SYSTEM, so -Werror does not apply to them.
get_target_property(_cpputest_inc PkgConfig::CPPUTEST INTERFACE_INCLUDE_DIRECTORIES)
if(_cpputest_inc)
  target_include_directories(test_main SYSTEM PUBLIC ${_cpputest_inc})
endif()

# untangle_add_suite(NAME SOURCES ... LIBS ...): one test executable, with its
# groups registered in CTest as NAME.<Group> after every build.
function(untangle_add_suite name)
  cmake_parse_arguments(S "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${S_SOURCES})
  target_link_libraries(${name} PRIVATE test_main ${S_LIBS})
  untangle_host_flags(${name})
  set(ctest_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_groups.cmake")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D EXE=$<TARGET_FILE:${name}> -D OUT=${ctest_file} -D PREFIX=${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/CppUTestDiscover.cmake
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${ctest_file})
endfunction()

foreach(layer leg_model observer reaction hal robots sim_host sim_host_plant sim_host_runner sim_host_obstacles sim_host_offline firmware capi install planner_link)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# Each public header of the core compiles on its own (a build check: the
# build fails on a header that misses an include).
add_subdirectory(build_checks/header_self_contained)

# The firmware-side proof (cmake/NoHeapScan.cmake) is itself tested: it must
# reject an object that allocates and accept one that does not.
add_test(NAME build.NoHeapScanDetectsHeap
  COMMAND ${CMAKE_COMMAND} -D SRC=${CMAKE_CURRENT_SOURCE_DIR}/build_checks
          -D SCAN=${PROJECT_SOURCE_DIR}/cmake/NoHeapScan.cmake
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/build_checks
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_checks/no_heap_scan_test.cmake)

# `make docs` (docs/Doxyfile): the API reference builds from the /// comments.
find_program(UNTANGLE_DOXYGEN doxygen)
add_test(NAME docs.Doxygen
  COMMAND ${CMAKE_COMMAND} -D DOXYGEN=${UNTANGLE_DOXYGEN} -D SRC=${PROJECT_SOURCE_DIR}
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/docs -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/doxygen_test.cmake)
set_tests_properties(docs.Doxygen PROPERTIES TIMEOUT 120)
