add_executable(test_solid test_material.cpp test_loads.cpp test_grid_traction.cpp test_energy.cpp test_mesh.cpp
                          test_setup_checks.cpp test_eroding_contact.cpp
                          test_motion_bound_load.cpp)
target_link_libraries(test_solid PRIVATE blast_solid blast_common GTest::gtest_main blast_warnings)
target_compile_definitions(test_solid PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_solid)
# Threads (docs/SOLID.md, "Threads"): the same bits at one and two threads.
add_executable(test_threads test_threads_determinism.cpp test_contact_threads.cpp test_contact_update.cpp
                            test_contact_witness.cpp test_traction_threads.cpp)
target_link_libraries(test_threads PRIVATE blast_solid blast_common OpenMP::OpenMP_CXX GTest::gtest_main blast_warnings)
gtest_discover_tests(test_threads)
# The restart state (solid_solver/restart/): a resumed run is the uninterrupted one, bit for bit.
add_executable(test_solid_restart test_restart.cpp)
target_link_libraries(test_solid_restart PRIVATE blast_solid blast_common GTest::gtest_main blast_warnings)
target_compile_definitions(test_solid_restart PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_solid_restart)
