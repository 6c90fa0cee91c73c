# Fracture verification: S4 of docs/PHYSICS.md §4 (the crack-band bar), the pressurised plate
# cracking radially from its hole, and a block breaking into fragments.
add_executable(test_fracture_verification s4_crack_band.cpp hole_plate.cpp fragmentation.cpp borehole_block.cpp
                                          fdem_contact.cpp)
target_link_libraries(test_fracture_verification PRIVATE blast_solid blast_common
                                                         GTest::gtest_main blast_warnings)
target_compile_definitions(test_fracture_verification PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fracture_verification PROPERTIES TIMEOUT 300)
