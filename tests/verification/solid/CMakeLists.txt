# Solid verification cases S1-S3 of docs/PHYSICS.md §4, asserting observed orders.
add_executable(test_solid_verification s1_bar_wave.cpp s2_patch.cpp s3_lame.cpp)
target_link_libraries(test_solid_verification PRIVATE blast_solid blast_common GTest::gtest_main
                                                      blast_warnings)
gtest_discover_tests(test_solid_verification PROPERTIES TIMEOUT 300)

# The solid-only scenes through the real coupler (no gas process).
add_executable(test_solid_coupled test_solid_coupled.cpp)
target_link_libraries(test_solid_coupled PRIVATE blast_common blast_test_support
                                                 GTest::gtest_main blast_warnings)
target_compile_definitions(test_solid_coupled PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_solid_coupled coupler solid_solver)
gtest_discover_tests(test_solid_coupled TEST_PREFIX "Solid." PROPERTIES TIMEOUT 300)
