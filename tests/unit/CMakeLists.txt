# Unit tests, one folder per concept, mirroring the sources.
foreach(concept config coupling grid io gas solid fracture contact fragments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${concept}/CMakeLists.txt)
    add_subdirectory(${concept})
  endif()
endforeach()
