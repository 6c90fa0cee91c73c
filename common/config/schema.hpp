// blast::config — declarative scene schema (docs/DESIGN.md §8, docs/CONTRIBUTING.md rule 8).
//
// Every scene key is declared exactly once in code, with its default, unit, allowed range
// and one line of documentation. `ObjectSchema::resolve` checks a user's JSON against the
// declaration and returns the resolved scene (every default filled in). A user mistake
// throws `ConfigError`, whose message names the JSON path, the offending value, what was
// expected and, for unknown keys, the closest declared key ("did you mean ...").
//
// Paths are written the way users read them: `gas.eos.type`, `gas.probes[2].position`.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace blast::config {

/// A mistake in the user's scene. `path()` is the dotted JSON path ("" for the whole file).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string path, const std::string& message);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Marker for a key that has no default: the user must give it.
struct Required {};

/// A default value, or `Required{}`.
using Default = std::variant<Required, nlohmann::json>;

/// Closed or open bounds on a number (or on each component of a vector).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;  ///< "(0, inf)", "[0, 1]", ...
};

/// How an object-valued key behaves when the user leaves it out.
enum class Presence {
  Required,   ///< must be given
  Defaulted,  ///< filled in from its own defaults when absent
  Optional,   ///< absent stays absent (e.g. no `gas` section: solid-only run)
};

class ObjectSchema;
namespace detail {
struct SchemaAccess;
}

/// One declared key of an object. Built through ObjectSchema's declaration methods.
struct KeySpec;

/// An object node of the schema: a set of declared keys.
class ObjectSchema {
 public:
  explicit ObjectSchema(std::string doc = "");
  ~ObjectSchema();
  ObjectSchema(const ObjectSchema&);
  ObjectSchema& operator=(const ObjectSchema&);
  ObjectSchema(ObjectSchema&&) noexcept;
  ObjectSchema& operator=(ObjectSchema&&) noexcept;

  // --- declarations (each returns *this for chaining) ------------------------------------
  ObjectSchema& number(std::string key, Default def, std::string unit, Range range, std::string doc);
  ObjectSchema& integer(std::string key, Default def, Range range, std::string doc);
  /// `choices` empty: any string.
  ObjectSchema& string(std::string key, Default def, std::vector<std::string> choices,
                       std::string doc);
  ObjectSchema& boolean(std::string key, Default def, std::string doc);
  /// A fixed-length (`length` > 0) or any-length (`length` == 0) array of numbers, each in
  /// `range`. `integers` requires whole numbers.
  ObjectSchema& vector(std::string key, Default def, std::size_t length, std::string unit,
                       Range range, std::string doc, bool integers = false);
  ObjectSchema& object(std::string key, ObjectSchema child, Presence presence);
  /// An object whose keys depend on its discriminator (e.g. `"model": "linear-ode"`).
  /// `default_choice` empty: the discriminator is required.
  ObjectSchema& variant(std::string key, std::string discriminator,
                        std::map<std::string, ObjectSchema> alternatives, Presence presence,
                        std::string default_choice, std::string doc);
  /// An array of objects of one schema, with at least `min_count` elements. Absent: [].
  ObjectSchema& array(std::string key, ObjectSchema element, std::size_t min_count,
                      std::string doc);
  /// An object passed through unvalidated (options for third-party solvers). Absent: {}.
  ObjectSchema& free_object(std::string key, std::string doc);
  /// An array of strings (the participant sections' `arguments`, `writes`), each one of
  /// `choices` unless empty. Not part of the model document format (docs/DESIGN.md §8):
  /// only the scene's own keys use it.
  ObjectSchema& strings(std::string key, Default def, std::string doc);
  /// Appends every key of `other` (a key declared in both: a bug of ours).
  ObjectSchema& extend(const ObjectSchema& other);

  /// The declared keys' names, in declaration order.
  std::vector<std::string> key_names() const;

  // --- use ------------------------------------------------------------------------------
  /// Checks `input` against the declaration and returns it with every default filled in.
  /// `path` is the dotted path of this object inside the scene ("" at the top).
  /// Throws ConfigError on the first mistake found.
  nlohmann::json resolve(const nlohmann::json& input, const std::string& path = "") const;

  /// Writes one Markdown table row per declared key (recursing into objects and variants):
  /// path | type | default | unit | range or choices | doc.
  void document(std::ostream& out, const std::string& path = "") const;

  const std::string& doc() const;

  // --- as a document ----------------------------------------------------------------------
  /// The schema as the JSON document of `EXE --describe` (common/config/describe.hpp):
  /// {"doc": "...", "keys": [{"key": ..., "kind": ..., "doc": ..., ...}, ...]}.
  nlohmann::json to_json() const;
  /// The schema of a document written by to_json (or by hand, by a third party). Hostile
  /// input: anything malformed (wrong kinds, unknown members, a default failing its own
  /// checks, nesting deeper than 32, absurd sizes) throws ConfigError whose message names
  /// `origin` and the JSON path inside the document ("keys[2].range.min").
  static ObjectSchema from_json(const nlohmann::json& document, const std::string& origin);

 private:
  friend struct detail::SchemaAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads and parses a JSON file. Missing or unreadable file, or malformed JSON: ConfigError
/// whose message names the file and, for a syntax error, the line and column.
nlohmann::json load_json_file(const std::filesystem::path& file);

/// The closest of `candidates` to `key` by edit distance, if close enough to suggest.
std::optional<std::string> did_you_mean(const std::string& key,
                                        const std::vector<std::string>& candidates);

}  // namespace blast::config
