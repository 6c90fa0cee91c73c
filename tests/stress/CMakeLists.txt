# The stress suite (issue 14; docs/STRESS.md): one ctest per scene of configs/stress/, label
# stress, each running the scene through the coupler and asserting its documented outcome.
# TIMEOUT bounds a run's wall time (a scene that stops must stop within it); no test times
# itself. `ctest -L stress` runs the suite.
add_executable(test_stress test_stress.cpp)
target_link_libraries(test_stress PRIVATE blast_common blast_test_support GTest::gtest_main
                                          blast_warnings)
target_compile_definitions(test_stress PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_stress coupler gas_solver solid_solver)

# blast_stress_test(<TEST name in test_stress.cpp> <timeout in s>)
function(blast_stress_test name timeout)
  add_test(NAME Stress.${name} COMMAND test_stress --gtest_filter=Stress.${name})
  set_tests_properties(Stress.${name} PROPERTIES LABELS stress TIMEOUT ${timeout})
endfunction()

# TIMEOUT per scene: a few times its measured wall time in a Dev -O2 build on the shared 2-core
# machine (docs/STRESS.md); a scene that stops has the coupler's kill limit of the test, 60 s.
blast_stress_test(Charge1500 240)
blast_stress_test(Charge1800 240)
blast_stress_test(Charge1800Adaptive 240)
blast_stress_test(Charge1800ErosionOff 90)
blast_stress_test(YoungDiv100 240)
blast_stress_test(YoungX100 240)
blast_stress_test(Gmesh48 240)
blast_stress_test(Gmesh96 240)
blast_stress_test(Gmesh96Shipped 240)
blast_stress_test(Gmesh96Window25us 240)
blast_stress_test(Gmesh192 240)
blast_stress_test(Element0002 900)
blast_stress_test(Window1e8 240)
blast_stress_test(Window1e4 240)
blast_stress_test(Permeability0 240)
blast_stress_test(Permeability1e3 240)
blast_stress_test(Permeability1e2 90)
blast_stress_test(Step8FixedPoint 240)
blast_stress_test(SolidMaxSubsteps 90)
blast_stress_test(Porosity1e3 240)
blast_stress_test(Porosity1e3FixedPoint 240)
# The dense charges at the stress scenes' fixed 10 us windows with the gas first run to the end
# with the solid's own balance fine, and miss the summary's 2 % budget and 1 % interface targets
# by the serial-explicit lag (docs/STRESS.md): the tests assert that outcome, the last line that
# names the targets and the coupling keys, and exit 3 with --fail-on-missed-target.

# The erosion policy on its own (solid_solver/fem/erosion.hpp), without a coupled run.
add_executable(test_erosion test_erosion.cpp)
target_link_libraries(test_erosion PRIVATE blast_solid blast_common GTest::gtest_main
                                           blast_warnings)
gtest_discover_tests(test_erosion PROPERTIES LABELS stress)
