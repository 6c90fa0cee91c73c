// blast::config — a participant section: the generic keys every participant has (they belong
// to the coupling protocol, not to a model) and, when its executable describes itself, the
// keys of its model.
#include "common/config/messages.hpp"
#include "common/config/scene.hpp"
#include "common/config/scene_schema_sections.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace blast::config {

namespace {

using nlohmann::json;

/// The keys the coupler reserves in every participant section.
const std::vector<std::string> kReserved{"model",  "executable", "arguments", "describe",
                                         "writes", "order",      "checkpoint", "threads"};

/// `writes`, `order` and `checkpoint`, with the description's values as defaults (or required).
ObjectSchema protocol_keys(Default writes, Default order, bool checkpoint) {
  ObjectSchema keys;
  keys.strings("writes", std::move(writes),
               "interface fields this participant writes (describe true: by default what its "
               "program describes)")
      .integer("order", std::move(order), Range::closed(-1e6, 1e6),
               "its place in a serial-explicit window, lower first (describe true: by default what "
               "its program describes)")
      .boolean("checkpoint", checkpoint,
               "the program saves and restores its state when a window is repeated (implicit "
               "coupling); by default what it describes, false when it says nothing");
  return keys;
}

/// The user's launch keys only: the rest of the section is checked once the model is known.
json launch_part(const json& value) {
  if (!value.is_object()) return value;  // the schema says what is wrong with it
  json out = json::object();
  for (const std::string& key : launch_keys().key_names())
    if (value.contains(key)) out[key] = value.at(key);
  return out;
}

void check_not_reserved(const std::string& section, const std::string& executable,
                        const std::string& model, const ObjectSchema& keys) {
  for (const std::string& key : keys.key_names()) {
    if (std::find(kReserved.begin(), kReserved.end(), key) == kReserved.end()) continue;
    const std::string path = section + ".executable";
    throw ConfigError(
        path, fmt::format("{}: model '{}' of '{}' declares the key '{}', which every participant "
                          "section reserves ({}); rename it in that program's description",
                          path, model, executable, key, detail::join(kReserved, ", ")));
  }
}

/// Each written field names a segment slot: 1 to 31 characters.
void check_writes(const json& resolved, const std::string& section) {
  const json& writes = resolved.at("writes");
  for (std::size_t i = 0; i < writes.size(); ++i) {
    const auto& name = writes[i].get_ref<const std::string&>();
    if (!name.empty() && name.size() < 32) continue;
    const std::string path = detail::element_path(section + ".writes", i);
    throw ConfigError(path, fmt::format("{} = {}: a field name has 1 to 31 characters", path,
                                        detail::format_value(writes[i])));
  }
}

}  // namespace

ObjectSchema launch_keys() {
  ObjectSchema keys;
  keys.string("executable", Required{}, {},
              "program to run: a bare name is looked up beside the coupler, then on PATH; a "
              "name with a '/' is taken from the current directory")
      .strings("arguments", json::array(),
               "given to the program before the coupler's own (and before --describe)")
      .integer("threads", 0, Range::closed(0, 1024),
               "OpenMP threads of the program (OMP_NUM_THREADS); 0: auto, every core when the "
               "participants take turns (serial-explicit, implicit), the cores shared among "
               "them in parallel-explicit, or the coupler's own OMP_NUM_THREADS when set")
      .boolean("describe", true,
               "ask the program what it implements (EXE arguments --describe) and check this "
               "section against its model's keys; false: writes and order are required and "
               "options passes unchecked");
  return keys;
}

ObjectSchema undescribed_participant_schema() {
  ObjectSchema schema("a participant whose program is not asked for its keys (describe false)");
  schema.extend(launch_keys())
      .extend(protocol_keys(Required{}, Required{}, false))
      .free_object("options", "passed to the program as given, not checked here");
  return schema;
}

ObjectSchema described_participant_schema(const std::string& section,
                                          const std::string& executable,
                                          const Description& description) {
  std::map<std::string, ObjectSchema> alternatives;
  for (const auto& [name, model] : description) {
    check_not_reserved(section, executable, name, model.keys);
    ObjectSchema alternative(model.doc);
    alternative.extend(launch_keys())
        .extend(protocol_keys(json(model.writes), json(model.order), model.checkpoint))
        .extend(model.keys);
    alternatives.emplace(name, std::move(alternative));
  }
  const std::string only = description.size() == 1 ? description.begin()->first : "";
  ObjectSchema holder;
  // Optional: a section is there only if the scene has it (the holder is never resolved empty).
  holder.variant(section, "model", std::move(alternatives), Presence::Optional, only,
                 fmt::format("participant '{}': program '{}' and the keys of its model", section,
                             executable));
  return holder;
}

json resolve_participant(const std::string& section, const json& value,
                         const Describer& describer) {
  const json launch = launch_keys().resolve(launch_part(value), section);
  json resolved;
  if (!launch.at("describe").get<bool>()) {
    resolved = undescribed_participant_schema().resolve(value, section);
  } else {
    const std::string executable = launch.at("executable").get<std::string>();
    const Description description = describer.describe(
        section, executable, launch.at("arguments").get<std::vector<std::string>>());
    resolved = described_participant_schema(section, executable, description)
                   .resolve(json{{section, value}})
                   .at(section);
  }
  check_writes(resolved, section);
  return resolved;
}

}  // namespace blast::config
