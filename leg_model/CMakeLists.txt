# leg_model: kinematics and rigid-body dynamics of one leg (planar, spirit3),
# templated on the scalar type. Core code: no heap, no exceptions, no libm.
add_library(leg_model STATIC src/leg_model.cpp)
target_include_directories(leg_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(leg_model PUBLIC Eigen3::Eigen)
untangle_core_flags(leg_model)
