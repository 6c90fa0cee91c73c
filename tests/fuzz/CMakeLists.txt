# SceneFuzz (issue 12): scenes mutated from configs/**/*.json, loaded in-process and through
# the real coupler; every one accepted or refused with a message, no crash, no hang.
add_executable(test_scene_fuzz scene_fuzz.cpp mutations.cpp)
target_link_libraries(test_scene_fuzz PRIVATE blast_common blast_gas_schema blast_solid_schema
                                              blast_linear_ode_schema blast_test_support
                                              GTest::gtest_main blast_warnings)
target_compile_definitions(test_scene_fuzz PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_scene_fuzz coupler gas_solver solid_solver blast_test_linear_solid
                                 blast_test_linear_gas)
gtest_discover_tests(test_scene_fuzz PROPERTIES TIMEOUT 900)
