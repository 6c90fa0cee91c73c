add_executable(test_grid test_grid.cpp test_solid_volume.cpp)
target_link_libraries(test_grid PRIVATE blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_grid)
