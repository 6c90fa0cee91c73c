add_library(blast_test_support STATIC run_process.cpp scene_run.cpp)
target_include_directories(blast_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blast_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json PRIVATE blast_warnings)
