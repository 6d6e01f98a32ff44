# leg_model suite: kinematics and dynamics of the planar and spirit3 legs,
# checked against independent oracles (libm, finite differences, an
# Eigen::AngleAxis chain, and Orocos KDL's rigid-body solvers).
#
# Orocos KDL (Debian liborocos-kdl-dev): its CMake config defines only the
# variables orocos_kdl_INCLUDE_DIRS and orocos_kdl_LIBRARIES (= orocos-kdl, a
# plain library name, no imported target); its headers are in /usr/include/kdl.
# The KDL reference is a required part of the suite: a missing KDL fails the
# configure step rather than silently dropping the strongest check.
find_package(orocos_kdl REQUIRED)

untangle_add_suite(leg_model_tests
  SOURCES
    test_scalar_math.cpp
    test_dynamics.cpp
    test_kinematics.cpp
    test_energy.cpp
    test_symmetry.cpp
    test_kdl_reference.cpp
    test_noheap.cpp
    test_params.cpp
    test_fixed_point.cpp
  LIBS
    untangle::leg_model
    ${orocos_kdl_LIBRARIES})
target_include_directories(leg_model_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
