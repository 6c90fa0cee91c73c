# blast::config — the declarative scene schema (docs/DESIGN.md §8): the core sections, the
# generic keys of a participant section, schema documents and `--describe`. The models' own
# keys live with the models (gas_solver/schema.cpp, solid_solver/schema.cpp, ...). Internal
# headers: schema_internal.hpp, messages.hpp, json_file.hpp, scene_schema_sections.hpp.
target_sources(blast_common PRIVATE
  describe.cpp
  did_you_mean.cpp
  json_file.cpp
  messages.cpp
  scene.cpp
  scene_limits.cpp
  scene_schema.cpp
  scene_schema_coupling.cpp
  scene_schema_grid.cpp
  scene_schema_participants.cpp
  scene_schema_scene.cpp
  schema.cpp
  schema_document.cpp
  schema_json.cpp
  schema_resolve.cpp)
