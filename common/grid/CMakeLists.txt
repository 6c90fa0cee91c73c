# blast::grid — the interface G-mesh and the solid-to-grid mapping (docs/DESIGN.md §4).
target_sources(blast_common PRIVATE grid.cpp solid_volume.cpp crack_permeability.cpp)
