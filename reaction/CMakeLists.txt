# reaction: the swing-leg disentanglement state machine (core code).
add_library(reaction STATIC src/reaction.cpp)
target_include_directories(reaction PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(reaction PUBLIC observer leg_model)
untangle_core_flags(reaction)
