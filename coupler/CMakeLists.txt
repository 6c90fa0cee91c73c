# blast_coupler: the coupler's logic as a library (used by the executable, the tests and the
# benchmarks); coupler: its command-line front end.
add_library(blast_coupler STATIC run.cpp supervisor.cpp child_process.cpp participants.cpp results_lock.cpp
                                 histories.cpp summary.cpp describe.cpp executable.cpp reaper.cpp
                                 implicit.cpp restart.cpp window_control.cpp)
target_link_libraries(blast_coupler PUBLIC blast_common PRIVATE blast_warnings)

add_executable(coupler main.cpp)
target_link_libraries(coupler PRIVATE blast_coupler CLI11::CLI11 blast_warnings)
