add_library(observer STATIC src/observer.cpp)
target_include_directories(observer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(observer PUBLIC leg_model)
untangle_core_flags(observer)
