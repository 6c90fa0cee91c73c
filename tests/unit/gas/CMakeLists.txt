# Unit tests of the gas solver (gas_solver/, blast::gas).
add_executable(test_gas_unit test_eos.cpp test_h_matrix.cpp test_step8.cpp test_geometry.cpp
                             test_step8_isentrope.cpp test_step8_sweep.cpp
                             test_stability.cpp test_step8_row.cpp
                             test_multigrid.cpp test_solid_volume_input.cpp
                             test_scene_checks.cpp test_charges.cpp test_checkpoint.cpp
                             test_output_resume.cpp test_implicit_order.cpp
                             test_explicit_positivity.cpp
                             test_implicit_dense_gas.cpp
                             test_implicit_flooding.cpp)
target_link_libraries(test_gas_unit PRIVATE blast_gas blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_gas_unit TEST_PREFIX "Gas." PROPERTIES TIMEOUT 120)
