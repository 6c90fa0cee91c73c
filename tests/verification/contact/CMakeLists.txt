# S5 (docs/PHYSICS.md §4): two bars colliding at ±v0, stepped by fem::Solid with contact.
add_executable(test_contact_verification s5_colliding_bars.cpp sliding_block.cpp)
target_link_libraries(test_contact_verification PRIVATE blast_solid blast_common
                                                        GTest::gtest_main blast_warnings)
gtest_discover_tests(test_contact_verification PROPERTIES TIMEOUT 300)
