// blast::config — the blastsim scene file (docs/DESIGN.md §8).
//
// A scene has three core sections, declared here (scene_schema_*.cpp): `scene`, `grid` and
// `coupling`. Every other top-level key is a participant section (its name: 1 to 31
// characters of a-z, 0-9, '_', '-'; at most 4). A participant section's generic keys belong
// to the protocol and are declared here too (scene_schema_participants.cpp): `executable`,
// `arguments`, `describe`, `writes`, `order`. Its other keys belong to its model: with
// `describe` true (the default) the coupler asks a Describer (describe.hpp) what the
// executable implements and checks the section against that model's keys (the section's
// `model` key picks one; it may be left out when there is only one); with `describe` false,
// `writes` and `order` are required and `options` passes unchecked. The resolved scene holds
// `writes` and `order` of every participant explicitly.
#pragma once

#include "common/config/describe.hpp"
#include "common/config/schema.hpp"

#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace blast::config {

/// The declaration of the core sections (`scene`, `grid`, `coupling`).
const ObjectSchema& core_schema();

/// True for the top-level keys every scene has; every other top-level key is a participant.
bool is_core_section(const std::string& key);

/// The schema of participant section `section` whose executable describes itself as
/// `description`: a variant on `model`, each model's keys plus the generic keys.
/// A model declaring a generic key itself: ConfigError naming `<section>.executable`.
ObjectSchema described_participant_schema(const std::string& section,
                                          const std::string& executable,
                                          const Description& description);

/// Reads, validates and resolves a scene file. Throws ConfigError naming the file and the
/// JSON path of the first mistake.
nlohmann::json load_scene(const std::filesystem::path& file, const Describer& describer);

/// Validates and resolves an in-memory scene (`origin` names it in messages).
nlohmann::json resolve_scene(const nlohmann::json& scene, const std::string& origin,
                             const Describer& describer);

/// The Markdown rows (coupler --list-keys) of the core keys, the generic keys of a
/// participant section and, per (section, executable, description) given, that section's keys.
struct DescribedSection {
  std::string section;
  std::string executable;
  Description description;
};
void document_scene(std::ostream& out, const std::vector<DescribedSection>& sections);

}  // namespace blast::config
