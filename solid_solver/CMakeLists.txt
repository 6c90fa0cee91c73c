# solid_solver: the FE/DE rock participant (paper §4, docs/DESIGN.md §6).
#   blast_solid   mesh/ (Gmsh, .msh), material/ (laws by name), fem/ (triangle kernel, model,
#                 central differences), loads/ (wetted edges), fracture/, contact/,
#                 fragments/, setup (scene -> model), output
#   solid_solver  the participant's main
#   blast_solid_schema  the model's scene keys (--describe), without Gmsh or the physics
set(BLAST_SOLID_SOURCES
  mesh/mesh.cpp
  mesh/gmsh_mesh.cpp
  material/law.cpp
  fem/solid.cpp
  fem/erosion.cpp
  fem/state.cpp
  loads/pressure.cpp
  loads/grid_traction.cpp
  loads/state.cpp
  setup.cpp
  crack_flow.cpp
  output.cpp)
# The discrete half (paper §4): fracture/ (Rankine crack band, node splitting), contact/
# (binned search, potential contact, walls), fragments/ (pieces, sizes, fits). Each folder's
# list (fracture/sources.cmake, contact/sources.cmake, fragments/sources.cmake) appends its
# files to BLAST_SOLID_SOURCES; a lost one fails the configure.
foreach(part fracture contact fragments restart)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}/sources.cmake)
endforeach()
add_library(blast_solid_schema STATIC schema.cpp)
target_link_libraries(blast_solid_schema PUBLIC blast_common PRIVATE blast_warnings)

add_library(blast_solid STATIC ${BLAST_SOLID_SOURCES})
target_link_libraries(blast_solid PUBLIC blast_common blast_gmsh blast_solid_schema
                      PRIVATE blast_warnings PkgConfig::XXHASH)

add_executable(solid_solver main.cpp)
target_link_libraries(solid_solver PRIVATE blast_solid blast_warnings)
