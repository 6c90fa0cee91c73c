# Gas solver benchmark: cell-updates per second, explicit and implicit (docs/GAS.md).
add_executable(bench_gas ${CMAKE_CURRENT_LIST_DIR}/bench_gas.cpp)
target_link_libraries(bench_gas PRIVATE blast_gas blast_warnings)
# Implicit against explicit on the gas-only scene refined (issue 13 item 4; docs/GAS.md).
add_executable(bench_gas_implicit ${CMAKE_CURRENT_LIST_DIR}/bench_gas_implicit.cpp)
target_link_libraries(bench_gas_implicit PRIVATE blast_gas blast_warnings)
target_compile_definitions(bench_gas_implicit PRIVATE BLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
