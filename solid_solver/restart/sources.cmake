# restart/: the solid's restart state, records (stream) and the state file (docs/COUPLING.md,
# "Restart"); each class's own records are in <folder>/state.cpp.
list(APPEND BLAST_SOLID_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/stream.cpp
  ${CMAKE_CURRENT_LIST_DIR}/file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/model.cpp)
