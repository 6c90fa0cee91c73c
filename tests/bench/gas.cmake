# Gas solver benchmark: cell-updates per second, explicit and implicit (docs/GAS.md).
add_executable(bench_gas ${CMAKE_CURRENT_LIST_DIR}/bench_gas.cpp)
target_link_libraries(bench_gas PRIVATE blast_gas blast_warnings)
