# Host simulator obstacle models (sim_host/obstacles): force laws, contact
# geometry, the field, scripted loads, and short closed-loop runs.
untangle_add_suite(sim_obstacles_tests
  SOURCES test_force_laws.cpp test_cord_contact.cpp test_contact_bounds.cpp test_field.cpp test_closed_loop.cpp test_reaction_closed_loop.cpp test_start_overlap.cpp
  LIBS sim_obstacles sim_plant)
