# robots: a robot as data. The description (header only, what the simulator
# and the tools take) here; the robot-file reader comes with it.
add_library(untangle_robot_description INTERFACE)
add_library(untangle::robot_description ALIAS untangle_robot_description)
target_include_directories(untangle_robot_description INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_robot_description INTERFACE untangle::leg_model)
