# fracture/: the Rankine crack band (cracks.hpp, header-only kernel) and node splitting.
list(APPEND BLAST_SOLID_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/fracture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/state.cpp)
