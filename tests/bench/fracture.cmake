# bench_fdem: triangle-steps per second of the whole solid step (forces, crack checks,
# splits; contact comes with the lead's integration) with fracture on and off (docs/FRACTURE.md).
add_executable(bench_fdem ${CMAKE_CURRENT_LIST_DIR}/bench_fdem.cpp)
target_link_libraries(bench_fdem PRIVATE blast_solid blast_common blast_warnings)
