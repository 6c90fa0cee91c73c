# Solid verification cases S1-S3 of PHYSICS.md §4, asserting observed orders.
add_executable(test_solid_verification s1_bar_wave.cpp s2_patch.cpp s3_lame.cpp)
target_link_libraries(test_solid_verification PRIVATE blast_solid blast_common GTest::gtest_main
                                                      blast_warnings)
gtest_discover_tests(test_solid_verification PROPERTIES TIMEOUT 300)
