# The C API (capi/, docs/C_API.md): its CppUTest suite (capi.Config,
# capi.BitExact) and the C example run as capi.Example.
untangle_add_suite(capi SOURCES test_capi.cpp LIBS untangle::capi)


add_executable(untangle_c_api_example ${PROJECT_SOURCE_DIR}/examples/c_api/main.c)
target_link_libraries(untangle_c_api_example PRIVATE untangle::capi)
set_target_properties(untangle_c_api_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
untangle_host_flags(untangle_c_api_example)
add_test(NAME capi.Example COMMAND untangle_c_api_example)
set_tests_properties(capi.Example PROPERTIES PASS_REGULAR_EXPRESSION "untangle C API: ticks=100")
