# Four layers (docs/CONTRIBUTING.md rule 11): unit/, verification/, coupling/, regression/; and bench/,
# which holds benchmarks (never timed tests).
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(coupling)
add_subdirectory(lint)
add_subdirectory(verification)
add_subdirectory(regression)
add_subdirectory(fuzz)
add_subdirectory(faults)
if(BLAST_BUILD_BENCH)
  add_subdirectory(bench)
endif()
