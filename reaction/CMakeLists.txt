# reaction: the swing-leg disentanglement state machine (core code).
add_library(untangle_reaction STATIC src/reaction.cpp)
add_library(untangle::reaction ALIAS untangle_reaction)
target_include_directories(untangle_reaction PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_reaction PUBLIC untangle::observer untangle::leg_model)
untangle_core_flags(untangle_reaction)
