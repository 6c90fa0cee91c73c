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
add_subdirectory(stress)
# bench/ is added by the top-level CMakeLists.txt, with or without the tests.
