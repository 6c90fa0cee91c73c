// blast::config — what a participant executable says about itself (docs/DESIGN.md §8).
//
// `EXE [arguments...] --describe` prints one JSON document on stdout and exits 0:
//   {"blastsim_describe": 1,
//    "models": {"<model>": {"doc": "...", "writes": ["pressure"], "order": 0,
//                           "checkpoint": false, "keys": DOCUMENT}, ...}}
// DOCUMENT is ObjectSchema::to_json (schema.hpp). `writes` are the interface fields the model
// writes; `order` its place in a serial-explicit window (lower first). The coupler asks a
// `Describer` for this when it resolves a participant section of a scene (scene.hpp); the
// coupler's Describer runs the executable (coupler/describe.hpp), the tests' holds the
// descriptions in memory.
#pragma once

#include "common/config/schema.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace blast::config {

/// The version of the document above ("blastsim_describe").
inline constexpr int kDescribeFormat = 1;

/// One model an executable implements.
struct ModelDescription {
  std::string doc;
  std::vector<std::string> writes;  ///< interface fields it writes
  std::int64_t order = 0;           ///< place in a serial-explicit window, lower first
  ObjectSchema keys;                ///< its keys in the scene section
  /// Saves and restores its state when a window is repeated (implicit coupling,
  /// docs/COUPLING.md §13); the document's optional member "checkpoint", false when absent.
  bool checkpoint = false;
};

/// Every model of one executable, by model name (the section's `model` key).
using Description = std::map<std::string, ModelDescription>;

/// The description of an executable with one model, `name`, documented by its keys' doc.
Description single_model(const std::string& name, std::vector<std::string> writes,
                         std::int64_t order, ObjectSchema keys);

/// The `--describe` document of `description`.
nlohmann::json description_to_json(const Description& description);

/// A `--describe` document read back. Anything malformed throws ConfigError whose message
/// names `origin` and the JSON path inside the document.
Description description_from_json(const nlohmann::json& document, const std::string& origin);

/// Parses `text` (the output of `EXE --describe`), nesting at most 64 deep, then
/// description_from_json. Not JSON: ConfigError naming `origin`.
Description parse_description(std::string_view text, const std::string& origin);

/// If "--describe" is one of argv[1..]: prints description_to_json(make()) on stdout and
/// returns true (main then returns 0); else false, and nothing is built.
bool describe_if_asked(int argc, const char* const* argv, const std::function<Description()>& make);

/// Learns what a participant section's executable implements.
class Describer {
 public:
  virtual ~Describer() = default;
  /// The description of `executable` run with `arguments` + --describe, for the scene
  /// section `section`. Failure: ConfigError naming `<section>.executable`.
  virtual Description describe(const std::string& section, const std::string& executable,
                               const std::vector<std::string>& arguments) const = 0;
};

/// Descriptions held in memory, by executable name (unit tests; tests that build a model
/// from a scene in-process). An executable it does not hold: ConfigError.
class InProcessDescriber : public Describer {
 public:
  explicit InProcessDescriber(std::map<std::string, Description> by_executable);
  Description describe(const std::string& section, const std::string& executable,
                       const std::vector<std::string>& arguments) const override;

 private:
  std::map<std::string, Description> by_executable_;
};

}  // namespace blast::config
