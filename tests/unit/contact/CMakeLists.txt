# Contact: the potential, the pair forces against an area-clipping reference and finite
# differences, the broad phase against brute force (built and updated), the skin rule, walls
# and friction.
add_executable(test_contact test_potential.cpp test_pair.cpp test_broad_phase.cpp
                            test_broad_phase_update.cpp
                            test_walls_friction.cpp test_coincident.cpp)
target_link_libraries(test_contact PRIVATE blast_solid blast_common GTest::gtest_main
                                           blast_warnings)
gtest_discover_tests(test_contact)
