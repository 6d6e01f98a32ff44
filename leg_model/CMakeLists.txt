# leg_model: kinematics and rigid-body dynamics of one leg (planar, spirit3),
# templated on the scalar type. Core code: no heap, no exceptions, no libm.
add_library(untangle_leg_model STATIC src/leg_model.cpp)
add_library(untangle::leg_model ALIAS untangle_leg_model)
target_include_directories(untangle_leg_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_leg_model PUBLIC Eigen3::Eigen)
untangle_core_flags(untangle_leg_model)
