# Unit tests of blast::config: the schema machinery, the scene schema, scene files, and every
# scene shipped under configs/.
add_executable(test_config
  test_configs.cpp
  test_did_you_mean.cpp
  test_scene.cpp
  test_scene_file.cpp
  test_schema.cpp)
target_link_libraries(test_config PRIVATE blast_common GTest::gtest_main blast_warnings)
target_compile_definitions(test_config PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_config)
