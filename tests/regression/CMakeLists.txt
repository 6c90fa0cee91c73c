# Regression tests of whole coupled runs: the outputs a user opens (scene.xdmf over gas.h5
# and solid.h5) and, for the paper's examples, the histories against stored references.
# Each runs the coupler and both participants on a scene of the source tree.
function(blast_regression_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE blast_common blast_test_support GTest::gtest_main
                                        blast_warnings)
  target_compile_definitions(${name} PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} coupler gas_solver solid_solver)
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 300)
endfunction()

blast_regression_test(test_outputs test_outputs_readback.cpp)
blast_regression_test(test_example2_gmeshes test_example2_gmeshes.cpp)
# Example 2 on G-mesh 3 to 0.2 ms against tests/regression/data/example2_gmesh3_histories.csv
# (regenerate: /usr/bin/python3 scripts/update_regression_reference.py).
blast_regression_test(test_example2_regression test_example2_regression.cpp)
blast_regression_test(test_example1_chamber test_example1_chamber.cpp)
# Example 2 on G-mesh 3 at 0.2 ms: the gas is in the cracks, the intact rock at ambient.
blast_regression_test(test_example2_gas_in_cracks test_example2_gas_in_cracks.cpp)
# Example 2 on G-mesh 3 with a permeable rock: the gas vents through the cracks, the hole
# pressure drops after it.
blast_regression_test(test_example2_venting test_example2_venting.cpp)
# Example 2 on G-mesh 3 with crack flow (docs/CRACK-FLOW.md): gas leaves the block through the
# cracks by 1 ms, the hole pressure falls after it, the energy budget closes.
blast_regression_test(test_example2_crack_flow test_example2_crack_flow.cpp)
# Scenes the models refuse (issue 12): a stiff gas over max_substeps, duplicate probe names,
# a charge or a coupled solid off the grid; non-zero exit and the key in the coupler's output.
blast_regression_test(test_scene_refusals test_scene_refusals.cpp)
# The bench of three holes fired in sequence to 0.7 ms: the holes fire in order at their
# delays (per-hole probe rise times), every charge burns, the energy budget closes.
blast_regression_test(test_bench_three_holes test_bench_three_holes.cpp)
