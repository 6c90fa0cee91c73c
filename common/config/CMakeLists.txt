# blast::config — the declarative scene schema (docs/DESIGN.md §8). Internal headers:
# schema_internal.hpp, messages.hpp, json_file.hpp, scene_schema_sections.hpp.
target_sources(blast_common PRIVATE
  did_you_mean.cpp
  json_file.cpp
  messages.cpp
  scene.cpp
  scene_schema.cpp
  scene_schema_coupling.cpp
  scene_schema_gas_porous_flow.cpp
  scene_schema_grid.cpp
  scene_schema_participants.cpp
  scene_schema_scene.cpp
  scene_schema_solid_fdem.cpp
  schema.cpp
  schema_document.cpp
  schema_resolve.cpp)
