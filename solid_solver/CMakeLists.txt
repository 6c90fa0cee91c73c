# solid_solver: the FE/DE rock participant (paper §4, DESIGN.md §6).
#   blast_solid   mesh/ (Gmsh, .msh), material/ (laws by name), fem/ (triangle kernel, model,
#                 central differences), loads/ (wetted edges), setup (scene -> model), output
#   solid_solver  the participant's main
add_library(blast_solid STATIC
  mesh/mesh.cpp
  mesh/gmsh_mesh.cpp
  material/law.cpp
  fem/solid.cpp
  loads/pressure.cpp
  setup.cpp
  output.cpp)
target_link_libraries(blast_solid PUBLIC blast_common blast_gmsh PRIVATE blast_warnings)

add_executable(solid_solver main.cpp)
target_link_libraries(solid_solver PRIVATE blast_solid blast_warnings)
