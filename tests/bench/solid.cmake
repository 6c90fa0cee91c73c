# bench_solid: triangle-steps per second of the solid kernel on Gmsh meshes of 1e3..1e6
# triangles, and the cost of the solid-volume mapping per window (docs/SOLID.md).
add_executable(bench_solid ${CMAKE_CURRENT_LIST_DIR}/bench_solid.cpp)
target_link_libraries(bench_solid PRIVATE blast_solid blast_common blast_warnings)
