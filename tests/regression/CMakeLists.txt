# Regression tests of whole coupled runs: the outputs a user opens (scene.xdmf over gas.h5
# and solid.h5) and, for the paper's examples, the histories against stored references.
add_executable(test_outputs test_outputs_readback.cpp)
target_link_libraries(test_outputs PRIVATE blast_common blast_test_support GTest::gtest_main
                                           blast_warnings)
target_compile_definitions(test_outputs PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_outputs coupler gas_solver solid_solver)
gtest_discover_tests(test_outputs PROPERTIES TIMEOUT 300)

add_executable(test_example2_gmeshes test_example2_gmeshes.cpp)
target_link_libraries(test_example2_gmeshes PRIVATE blast_test_support GTest::gtest_main
                                                    blast_warnings)
target_compile_definitions(test_example2_gmeshes PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_example2_gmeshes coupler gas_solver solid_solver)
gtest_discover_tests(test_example2_gmeshes PROPERTIES TIMEOUT 300)

# Example 2 on G-mesh 3 to 0.2 ms against tests/regression/data/example2_gmesh3_histories.csv
# (regenerate: /usr/bin/python3 scripts/update_regression_reference.py).
add_executable(test_example2_regression test_example2_regression.cpp)
target_link_libraries(test_example2_regression PRIVATE blast_test_support GTest::gtest_main
                                                       blast_warnings)
target_compile_definitions(test_example2_regression PRIVATE
                           BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_example2_regression coupler gas_solver solid_solver)
gtest_discover_tests(test_example2_regression PROPERTIES TIMEOUT 300)

add_executable(test_example1_chamber test_example1_chamber.cpp)
target_link_libraries(test_example1_chamber PRIVATE blast_test_support GTest::gtest_main
                                                    blast_warnings)
target_compile_definitions(test_example1_chamber PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_example1_chamber coupler gas_solver solid_solver)
gtest_discover_tests(test_example1_chamber PROPERTIES TIMEOUT 300)

# Example 2 on G-mesh 3 at 0.2 ms: the gas is in the cracks, the intact rock at ambient.
add_executable(test_example2_gas_in_cracks test_example2_gas_in_cracks.cpp)
target_link_libraries(test_example2_gas_in_cracks PRIVATE blast_common blast_test_support
                                                          GTest::gtest_main blast_warnings)
target_compile_definitions(test_example2_gas_in_cracks PRIVATE
                           BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_example2_gas_in_cracks coupler gas_solver solid_solver)
gtest_discover_tests(test_example2_gas_in_cracks PROPERTIES TIMEOUT 300)

# Example 2 on G-mesh 3 with a permeable rock: the gas vents through the cracks, the hole
# pressure drops after it.
add_executable(test_example2_venting test_example2_venting.cpp)
target_link_libraries(test_example2_venting PRIVATE blast_test_support GTest::gtest_main
                                                    blast_warnings)
target_compile_definitions(test_example2_venting PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_example2_venting coupler gas_solver solid_solver)
gtest_discover_tests(test_example2_venting PROPERTIES TIMEOUT 300)
