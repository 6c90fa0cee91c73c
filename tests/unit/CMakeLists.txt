# Unit tests, one folder per concept, mirroring the sources. A folder listed here that is
# missing fails the configure (its tests are not dropped silently).
foreach(concept config coupling grid io gas solid fracture contact fragments)
  add_subdirectory(${concept})
endforeach()
