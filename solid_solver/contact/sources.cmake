# contact/: binned search with a Verlet skin, Munjiza's potential contact, friction, walls
# (docs/CONTACT.md).
list(APPEND BLAST_SOLID_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/broad_phase.cpp
  ${CMAKE_CURRENT_LIST_DIR}/contact.cpp
  ${CMAKE_CURRENT_LIST_DIR}/contact_load.cpp
  ${CMAKE_CURRENT_LIST_DIR}/state.cpp)
