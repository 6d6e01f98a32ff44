# robots/: a robot as data. The description (robot_description.hpp) is plain
# structs over leg_model's LegParams (INTERFACE: no code); the robot-file
# reader (YAML, or a URDF through urdfdom with a YAML sidecar) is host code
# (exceptions, std containers, yaml-cpp, urdfdom). Host builds only, not installed.
add_library(untangle_robot_description INTERFACE)
add_library(untangle::robot_description ALIAS untangle_robot_description)
target_include_directories(untangle_robot_description INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_robot_description INTERFACE untangle::leg_model)

# urdfdom (Debian liburdfdom-dev 3.0): its config defines imported targets
# urdfdom::urdfdom_model (parseURDF) and the variable urdfdom_INCLUDE_DIRS,
# which carries console_bridge's headers too; console_bridge (the library
# urdfdom logs its parse errors through) comes from console_bridge_LIBRARIES.
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)

add_library(untangle_robot_files STATIC
  src/robot_file.cpp
  src/strict_yaml.cpp
  src/urdf_import.cpp
  src/check_robot.cpp
  src/key_text.cpp)
add_library(untangle::robot_files ALIAS untangle_robot_files)
target_include_directories(untangle_robot_files PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(untangle_robot_files SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(untangle_robot_files PUBLIC untangle::robot_description
                      PRIVATE untangle::reaction yaml-cpp urdfdom::urdfdom_model ${console_bridge_LIBRARIES})
untangle_host_flags(untangle_robot_files)
