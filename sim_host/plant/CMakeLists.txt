# sim_plant: the host simulator's walking plant (body + four planar legs +
# ground contact), the gait scheduler, the nominal Quad-SDK-style controller
# the simulator port of the board (the firmware's own BoardLoop over
# simulated drivers and link), the planner on the link's other end, and the
# fixed-tick Simulation that steps them. Host-only code.
add_library(sim_plant STATIC
  src/plant.cpp
  src/leg_ik.cpp
  src/gait.cpp
  src/nominal_controller.cpp
  src/simulation.cpp
  src/sim_port.cpp
  src/sim_planner.cpp
  src/fault_injection.cpp
  src/invariants.cpp)
target_include_directories(sim_plant PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sim_plant PUBLIC untangle::leg_model untangle::robot_description untangle::firmware Eigen3::Eigen)
untangle_host_flags(sim_plant)
