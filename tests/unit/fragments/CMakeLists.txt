add_executable(test_fragments test_label.cpp test_measure.cpp test_passing.cpp test_fit.cpp
  test_csv.cpp)
target_link_libraries(test_fragments PRIVATE blast_solid blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_fragments)
