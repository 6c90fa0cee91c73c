# The coupling runtime's own tests: test participants whose coupled answer is exact, and
# GoogleTest cases that run the coupler on the scenes next to them (docs/CONTRIBUTING.md rule 13).
# Its keys (--describe), also linked by the config tests that resolve scenes in-process.
add_library(blast_linear_ode_schema STATIC participants/linear_ode_schema.cpp)
target_link_libraries(blast_linear_ode_schema PUBLIC blast_common PRIVATE blast_warnings)
foreach(role solid gas)
  add_executable(blast_test_linear_${role} participants/linear_ode_participant.cpp)
  target_link_libraries(blast_test_linear_${role} PRIVATE blast_common blast_linear_ode_schema
                                                          blast_warnings)
  target_compile_definitions(blast_test_linear_${role} PRIVATE BLAST_LINEAR_ODE_SIDE="${role}")
endforeach()

# A model in a folder of its own (participants/<name>/CMakeLists.txt): adding the folder is
# the whole change (docs/CONTRIBUTING.md, "Adding a gas model"). Each folder's targets go into
# BLAST_TEST_PARTICIPANTS, which the coupled-run tests depend on.
set(BLAST_TEST_PARTICIPANTS "")
file(GLOB participant_folders CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/participants/*/CMakeLists.txt)
foreach(folder_list ${participant_folders})
  get_filename_component(folder ${folder_list} DIRECTORY)
  add_subdirectory(${folder})
endforeach()

# The same model through the C interface (common/coupling/blast_participant.h), as a
# third-party solver written in C would use it.
add_executable(blast_test_linear_gas_c participants/linear_gas.c)
target_link_libraries(blast_test_linear_gas_c PRIVATE blast_participant m blast_warnings)

add_executable(test_coupled_runs coupled_run.cpp SchemeOrder.cpp Subcycling.cpp Faults.cpp
                                 BadScenes.cpp CommandLine.cpp Outputs.cpp
                                 Summary.cpp ThreeParticipants.cpp ForgedSegments.cpp
                                 FullDisk.cpp Wrappers.cpp ChildEnvironment.cpp)
target_link_libraries(test_coupled_runs PRIVATE blast_coupler blast_common blast_test_support GTest::gtest_main
                                                blast_warnings)
target_compile_definitions(test_coupled_runs PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                  BLAST_PARTICIPANT_LIBRARY="$<TARGET_FILE:blast_participant>")
add_dependencies(test_coupled_runs coupler blast_test_linear_solid blast_test_linear_gas
                                   blast_test_linear_gas_c blast_participant gas_solver solid_solver
                                   ${BLAST_TEST_PARTICIPANTS})
gtest_discover_tests(test_coupled_runs PROPERTIES TIMEOUT 600)

# The C interface and the Python binding, linked as a third-party solver links them: against
# libblast_participant.so only (blast_common holds the same classes).
add_executable(test_c_interface CInterface.cpp coupled_run.cpp)
target_link_libraries(test_c_interface PRIVATE blast_participant blast_test_support
                                               GTest::gtest_main blast_warnings)
target_compile_definitions(test_c_interface PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                  BLAST_PARTICIPANT_LIBRARY="$<TARGET_FILE:blast_participant>")
add_dependencies(test_c_interface coupler blast_test_linear_solid blast_test_linear_gas
                                  blast_test_linear_gas_c)
gtest_discover_tests(test_c_interface PROPERTIES TIMEOUT 600)

# Implicit coupling (docs/COUPLING.md §13): the linear-ode participants only, so that these
# tests build without the solvers.
add_executable(test_implicit_coupling coupled_run.cpp ImplicitOrder.cpp ImplicitFailures.cpp
                                      ImplicitRestart.cpp)
target_link_libraries(test_implicit_coupling PRIVATE blast_coupler blast_common blast_test_support
                                                     blast_linear_ode_schema GTest::gtest_main
                                                     blast_warnings)
target_compile_definitions(test_implicit_coupling PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_implicit_coupling coupler blast_test_linear_solid blast_test_linear_gas
                                        blast_test_linear_gas_c)
gtest_discover_tests(test_implicit_coupling PROPERTIES TIMEOUT 600)

# On-disk restart (docs/COUPLING.md, "Restart") with the linear-ode participants.
add_executable(test_restart coupled_run.cpp restart_run.cpp Restart.cpp)
target_link_libraries(test_restart PRIVATE blast_common blast_test_support GTest::gtest_main
                                           blast_warnings)
target_compile_definitions(test_restart PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_restart coupler blast_test_linear_solid blast_test_linear_gas
                                   blast_test_linear_gas_c)
gtest_discover_tests(test_restart PROPERTIES TIMEOUT 600)

# Issue 12: Example 2 with the real solvers, its coupler killed and resumed (default suite).
add_executable(test_restart_example2 restart_run.cpp coupled_run.cpp RestartExample2.cpp)
target_link_libraries(test_restart_example2 PRIVATE blast_common blast_test_support
                                                    GTest::gtest_main blast_warnings)
target_compile_definitions(test_restart_example2 PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_restart_example2 coupler gas_solver solid_solver)
gtest_discover_tests(test_restart_example2 PROPERTIES TIMEOUT 300 LABELS restart)

# Adaptive windows (docs/COUPLING.md §15) with the linear-ode participants.
add_executable(test_adaptive_windows coupled_run.cpp restart_run.cpp AdaptiveWindows.cpp)
target_link_libraries(test_adaptive_windows PRIVATE blast_common blast_test_support GTest::gtest_main
                                                    blast_warnings)
target_compile_definitions(test_adaptive_windows PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_adaptive_windows coupler blast_test_linear_solid blast_test_linear_gas)
gtest_discover_tests(test_adaptive_windows PROPERTIES TIMEOUT 600)
