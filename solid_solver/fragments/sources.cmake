# fragments/: connected pieces of the mesh, their sizes, the passing curve and its fits.
list(APPEND BLAST_SOLID_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/label.cpp)
