untangle_add_suite(observer_tests
  SOURCES test_momentum_observer.cpp test_entanglement_detector.cpp test_body_force_estimator.cpp
  LIBS untangle::observer untangle::leg_model)
