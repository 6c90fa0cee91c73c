# Verification against exact solutions (docs/PHYSICS.md §4), asserting observed orders.
# A folder listed here that is missing fails the configure.
foreach(component gas solid fracture contact)
  add_subdirectory(${component})
endforeach()
