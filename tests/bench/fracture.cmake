# bench_fdem: triangle-steps per second of the whole solid step (forces, crack checks,
# splits, contact) with fracture and contact on, fracture only, and both off (docs/FDEM.md).
add_executable(bench_fdem ${CMAKE_CURRENT_LIST_DIR}/bench_fdem.cpp)
target_link_libraries(bench_fdem PRIVATE blast_solid blast_common blast_warnings)
