# Verification of the gas solver against exact answers (docs/PHYSICS.md §4, G1-G4) and Example 2;
# and the gas-only scene run through the real coupler.
add_executable(test_gas_verification test_g2_g3.cpp test_g4_barenblatt.cpp test_example2.cpp crack_flow.cpp
                                     test_peak_convergence.cpp)
target_link_libraries(test_gas_verification PRIVATE blast_gas blast_common GTest::gtest_main
                                                    blast_warnings)
gtest_discover_tests(test_gas_verification TEST_PREFIX "Gas." PROPERTIES TIMEOUT 300)

add_executable(test_gas_coupled test_gas_coupled.cpp)
target_link_libraries(test_gas_coupled PRIVATE blast_gas blast_common blast_test_support
                                               GTest::gtest_main blast_warnings)
target_compile_definitions(test_gas_coupled PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_gas_coupled coupler gas_solver)
gtest_discover_tests(test_gas_coupled TEST_PREFIX "Gas." PROPERTIES TIMEOUT 300)
