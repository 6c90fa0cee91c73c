# bench_threads: the solid's force loop, the fracturing borehole block and the mapping at 1
# and 2 OpenMP threads, the speed-up measured in one run (docs/SOLID.md, "Threads").
add_executable(bench_threads ${CMAKE_CURRENT_LIST_DIR}/bench_threads.cpp)
target_link_libraries(bench_threads PRIVATE blast_solid blast_common OpenMP::OpenMP_CXX blast_warnings)
