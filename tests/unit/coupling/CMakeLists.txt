add_executable(test_coupling_unit test_segment.cpp test_time_windows.cpp test_participant.cpp
                                  test_forged_segment.cpp test_acceleration.cpp)
target_link_libraries(test_coupling_unit PRIVATE blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_coupling_unit)

# Adaptive windows (docs/COUPLING.md §15): the controller and the coupler's estimate.
add_executable(test_window_control test_window_control.cpp)
target_link_libraries(test_window_control PRIVATE blast_coupler blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_window_control)
