# bench_fdem: triangle-steps per CPU and wall second of the whole solid step (forces, crack
# checks, splits, contact): the borehole block by phase (intact, cracking, fragmented), the
# scaling of pre-fragmented rock from 1e4 to 1e6 triangles, each beside the bare elastic
# kernel, and issue 5's first 800 steps (docs/CONTACT.md §9; docs/FDEM.md).
add_executable(bench_fdem ${CMAKE_CURRENT_LIST_DIR}/bench_fdem.cpp)
target_link_libraries(bench_fdem PRIVATE blast_solid blast_common OpenMP::OpenMP_CXX blast_warnings)
target_compile_definitions(bench_fdem PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
