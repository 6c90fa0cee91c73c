// blast::config — the core of the scene schema, assembled from its sections
// (scene_schema_*.cpp), and the Markdown table of every key (coupler --list-keys).
#include "common/config/scene.hpp"
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

namespace {

ObjectSchema make_core_schema() {
  ObjectSchema schema("a blastsim scene (docs/DESIGN.md §8); SI units throughout");
  schema.object("scene", scene_section(), Presence::Required)
      .object("grid", grid_section(), Presence::Required)
      .object("coupling", coupling_section(), Presence::Required);
  return schema;
}

/// The generic keys of every participant section, under the placeholder `<participant>`.
void document_generic_keys(std::ostream& out) {
  out << "| <participant> | object | optional |  |  | any other top-level key (1 to 31 "
         "characters of a-z, 0-9, _, -; at most 4): a participant. With describe true "
         "(default) its keys are those of the model its program describes (below), plus "
         "executable, arguments, describe, writes and order; with describe false: |\n";
  undescribed_participant_schema().document(out, "<participant>(describe=false)");
}

}  // namespace

const ObjectSchema& core_schema() {
  static const ObjectSchema schema = make_core_schema();
  return schema;
}

void document_scene(std::ostream& out, const std::vector<DescribedSection>& sections) {
  core_schema().document(out);
  document_generic_keys(out);
  for (const DescribedSection& s : sections)
    described_participant_schema(s.section, s.executable, s.description).document(out);
}

}  // namespace blast::config
