# gas_solver: the detonation-gas participant (paper §3; docs/DESIGN.md §5; docs/GAS.md).
# blast_gas holds the physics, one concept per file; gas_solver is its participant main;
# blast_gas_schema the model's scene keys (--describe), without the physics.
add_library(blast_gas_schema STATIC schema.cpp)
target_link_libraries(blast_gas_schema PUBLIC blast_common PRIVATE blast_warnings)

add_library(blast_gas STATIC
  eos/eos.cpp
  element/h_matrix.cpp
  geometry.cpp
  update.cpp
  step8.cpp
  detonation.cpp
  boundary.cpp
  solver.cpp
  integrators/explicit.cpp
  integrators/implicit.cpp
  integrators/multigrid.cpp
  integrators/factory.cpp
  scene.cpp
  output.cpp
  checkpoint.cpp)
target_link_libraries(blast_gas PUBLIC blast_common blast_gas_schema PRIVATE blast_warnings)
# the kernels call exp() per node: no errno, so that it can be inlined and vectorised
target_compile_options(blast_gas PRIVATE -fno-math-errno)
# step 8's rows and the upwind energy flux run in AVX2 lanes (target attribute, chosen at run time) from always-inline
# helpers that take vectors by value; their ABI note (-Wpsabi) does not apply: nothing with a
# vector argument is called across a translation unit
set_source_files_properties(step8.cpp update.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)

add_executable(gas_solver main.cpp)
target_link_libraries(gas_solver PRIVATE blast_gas blast_warnings)
