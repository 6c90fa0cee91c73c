add_executable(test_io test_h5_xdmf.cpp)
target_link_libraries(test_io PRIVATE blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_io)
