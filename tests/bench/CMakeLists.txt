# Benchmarks, not timed tests (the machines are shared and noisy). Run them from a release
# build:  cmake --preset release && cmake --build build/release && build/release/bin/bench_coupling
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE blast_coupler blast_warnings)
