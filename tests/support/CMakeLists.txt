add_library(blast_test_support STATIC run_process.cpp)
target_include_directories(blast_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blast_test_support PUBLIC GTest::gtest PRIVATE blast_warnings)
