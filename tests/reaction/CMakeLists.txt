untangle_add_suite(reaction_tests SOURCES test_swing_reaction.cpp test_contact_estimate.cpp LIBS untangle::reaction untangle::observer untangle::leg_model)
