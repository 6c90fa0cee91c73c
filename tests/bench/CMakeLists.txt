# Benchmarks, not timed tests (the machines are shared and noisy). Run them from a release
# build (README, "Benchmarks"); the release preset builds them on request only:
#   cmake --preset release && cmake --build --preset bench && build/release/bin/bench_coupling
#   cmake --build --preset release --target bench_fdem      # one of them
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE blast_coupler blast_warnings)

# One file per component: gas.cmake (bench_gas), solid.cmake (bench_solid, bench_mapping).
include(${CMAKE_CURRENT_SOURCE_DIR}/gas.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/solid.cmake)
# contact.cmake (bench_contact), fracture.cmake (bench_fdem: the whole solver with fracture).
include(${CMAKE_CURRENT_SOURCE_DIR}/contact.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/fracture.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/threads.cmake)  # bench_threads: 1 against 2 threads

# `bench`: every executable of this folder (the build preset "bench" builds it).
get_property(blast_bench_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
add_custom_target(bench DEPENDS ${blast_bench_targets})
