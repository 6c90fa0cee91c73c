# Unit tests of blast::config: the schema machinery, schema and --describe documents, the
# scene schema, scene files, the coupler's Describer, and every scene shipped under configs/.
# The models' descriptions come from their schema libraries (no process, no Gmsh).
add_executable(test_config
  test_configs.cpp
  test_did_you_mean.cpp
  test_process_describer.cpp
  test_scene.cpp
  test_scene_file.cpp
  test_scene_limits.cpp
  test_schema.cpp
  test_schema_json.cpp)
target_link_libraries(test_config PRIVATE blast_common blast_coupler blast_gas_schema
                                          blast_solid_schema blast_linear_ode_schema
                                          GTest::gtest_main blast_warnings)
target_compile_definitions(test_config PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_config)
