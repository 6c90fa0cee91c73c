target_sources(blast_common PRIVATE segment.cpp time_windows.cpp participant.cpp
                                    acceleration/accelerator.cpp acceleration/constant.cpp
                                    acceleration/aitken.cpp acceleration/iqn_ils.cpp
                                    acceleration/convergence.cpp)

# The participant library for third-party solvers: the C++ Participant and its C interface
# (blast_participant.h), shared so that Python can load it with ctypes.
add_library(blast_participant SHARED segment.cpp time_windows.cpp participant.cpp
                                     blast_participant.cpp)
target_include_directories(blast_participant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blast_participant PUBLIC Boost::headers fmt::fmt Threads::Threads rt
                                        PRIVATE nlohmann_json::nlohmann_json blast_warnings)
set_target_properties(blast_participant PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Python binding (python/blastsim_participant.py) copied beside the library, where it
# looks for it first: `PYTHONPATH=build/<preset>/lib` is then all a Python solver needs.
set(blast_participant_py ${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/blastsim_participant.py)
add_custom_command(OUTPUT ${blast_participant_py}
                   COMMAND ${CMAKE_COMMAND} -E copy
                           ${CMAKE_CURRENT_SOURCE_DIR}/python/blastsim_participant.py
                           ${blast_participant_py}
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/blastsim_participant.py)
add_custom_target(blast_participant_python DEPENDS ${blast_participant_py})
add_dependencies(blast_participant blast_participant_python)
