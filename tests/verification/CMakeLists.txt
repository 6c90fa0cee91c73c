# Verification against exact solutions (docs/PHYSICS.md §4), asserting observed orders.
foreach(component gas solid fracture contact)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
