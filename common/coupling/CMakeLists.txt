target_sources(blast_common PRIVATE segment.cpp time_windows.cpp participant.cpp)

# The participant library for third-party solvers: the C++ Participant and its C interface
# (blast_participant.h), shared so that Python can load it with ctypes.
add_library(blast_participant SHARED segment.cpp time_windows.cpp participant.cpp
                                     blast_participant.cpp)
target_include_directories(blast_participant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blast_participant PUBLIC Boost::headers fmt::fmt Threads::Threads rt
                                        PRIVATE blast_warnings)
set_target_properties(blast_participant PROPERTIES POSITION_INDEPENDENT_CODE ON)
