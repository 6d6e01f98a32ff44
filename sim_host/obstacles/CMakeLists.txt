# sim_obstacles: the host simulator's obstacle models (cords, bars, wires,
# nets, vines), the scripted test loads, and the field that applies them to
# the plant through its ExternalLoads hook. Host-only code.
add_library(sim_obstacles STATIC
  src/obstacle_spec.cpp
  src/force_law.cpp
  src/cord_contact.cpp
  src/scripted_force.cpp
  src/obstacle_field.cpp)
target_include_directories(sim_obstacles PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sim_obstacles PUBLIC sim_plant Eigen3::Eigen)
untangle_host_flags(sim_obstacles)
