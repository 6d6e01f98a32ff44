# Host simulator plant, gait and nominal controller (sim_host/plant).
untangle_add_suite(sim_plant_tests
  SOURCES test_plant.cpp test_gait_ik.cpp test_walking.cpp test_board_in_loop.cpp test_fault_injection.cpp test_model_mismatch.cpp test_body_force.cpp
  LIBS sim_plant)
