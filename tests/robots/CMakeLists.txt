# robots suite: robot files (robots/). spirit40.yaml against the built-in
# Spirit-40, the mirroring, every refusal's file:line:key, and the Go1 URDF's
# converted legs against an Orocos KDL chain built straight from urdfdom's
# model of the same URDF (an independent path: no code of the converter).
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)

untangle_add_suite(robots
  SOURCES
    test_robot_file.cpp
    test_go1_kdl.cpp
  LIBS
    untangle::robot_files
    urdfdom::urdfdom_model
    ${console_bridge_LIBRARIES}
    ${orocos_kdl_LIBRARIES}
    yaml-cpp)
target_include_directories(robots SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
# The robot files in the source tree; the refusal cases are written to the build tree.
target_compile_definitions(robots PRIVATE UNTANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                          ROBOTS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cases")
