# Benchmarks (Google Benchmark). Figures, not pass/fail: see README.md.
#
# observer_bench: ns per momentum-observer step for one leg (planar and
# spirit3, float and double), the models' dynamics() alone, sin_cos, and, in
# the same run, Orocos KDL's generic ChainDynParam (M, C qd, G) on the same
# Spirit-40 parameters, with the ratio. Run it from a Release build.
find_package(benchmark REQUIRED)

# Orocos KDL: its CMake package (Debian 12: 1.5.1) only sets variables, no
# imported target, so wrap it in one; fall back to pkg-config.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  find_library(UNTANGLE_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
  find_path(UNTANGLE_KDL_INCLUDE_DIR kdl/chaindynparam.hpp REQUIRED)
  add_library(untangle_kdl INTERFACE)
  target_link_libraries(untangle_kdl INTERFACE ${UNTANGLE_KDL_LIBRARY})
  target_include_directories(untangle_kdl SYSTEM INTERFACE ${UNTANGLE_KDL_INCLUDE_DIR})
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
  add_library(untangle_kdl INTERFACE)
  target_link_libraries(untangle_kdl INTERFACE PkgConfig::OROCOS_KDL)
  get_target_property(_kdl_inc PkgConfig::OROCOS_KDL INTERFACE_INCLUDE_DIRECTORIES)
  if(_kdl_inc)
    target_include_directories(untangle_kdl SYSTEM INTERFACE ${_kdl_inc})
  endif()
endif()

# The KDL wrapper is its own translation unit, compiled without the project's
# EIGEN_DONT_VECTORIZE so that KDL's inline Eigen code (JntArray, the inertia
# matrix) is the same as inside liborocos-kdl; observer_bench.cpp keeps every
# project-wide flag, so our step is timed as the core is built.
get_property(_bench_defs DIRECTORY PROPERTY COMPILE_DEFINITIONS)
list(REMOVE_ITEM _bench_defs EIGEN_DONT_VECTORIZE)
set_property(DIRECTORY PROPERTY COMPILE_DEFINITIONS ${_bench_defs})

add_library(kdl_reference OBJECT kdl_reference.cpp)
target_link_libraries(kdl_reference PUBLIC untangle_kdl Eigen3::Eigen)
untangle_host_flags(kdl_reference)

add_executable(observer_bench observer_bench.cpp)
target_compile_definitions(observer_bench PRIVATE EIGEN_DONT_VECTORIZE)
target_link_libraries(observer_bench PRIVATE kdl_reference untangle::observer untangle::leg_model benchmark::benchmark untangle_kdl)
# KDL and Eigen are third-party: SYSTEM, so -Werror does not apply to them.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
if(_eigen_inc)
  target_include_directories(kdl_reference SYSTEM PRIVATE ${_eigen_inc})
  target_include_directories(observer_bench SYSTEM PRIVATE ${_eigen_inc})
endif()
untangle_host_flags(observer_bench)

# sim_speed_bench: simulated seconds per wall second of the 4-leg robot, CSV
# logging off and on (make bench runs it after observer_bench).
add_executable(sim_speed_bench sim_speed_bench.cpp)
target_compile_definitions(sim_speed_bench PRIVATE EIGEN_DONT_VECTORIZE)
target_link_libraries(sim_speed_bench PRIVATE sim_runner)
untangle_host_flags(sim_speed_bench)
