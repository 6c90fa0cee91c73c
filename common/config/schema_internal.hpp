// Internal to blast::config: how ObjectSchema stores its declarations.
#pragma once

#include "common/config/schema.hpp"

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace blast::config {

/// What kind of value a declared key holds.
enum class Kind {
  Number,
  Integer,
  String,
  Boolean,
  Vector,
  Object,
  Variant,
  Array,
  FreeObject,
  Strings,  ///< an array of strings: the scene's own keys only (not in model documents)
};

/// One declared key. Which fields matter depends on `kind`.
struct KeySpec {
  Kind kind = Kind::Number;
  std::string key;
  std::string doc;
  std::string unit;                        ///< Number, Vector ("" or "1": no unit)
  Default def = Required{};                ///< Number, Integer, String, Boolean, Vector
  Range range;                             ///< Number, Integer, Vector elements
  std::vector<std::string> choices;        ///< String (empty: any); Variant: alternative names
  std::size_t length = 0;                  ///< Vector (0: any length)
  bool integers = false;                   ///< Vector of whole numbers
  Presence presence = Presence::Required;  ///< Object, Variant
  std::optional<ObjectSchema> child;       ///< Object; Array: the element schema
  std::size_t min_count = 0;               ///< Array
  std::string discriminator;               ///< Variant
  std::string default_choice;              ///< Variant ("": the discriminator is required)
  /// Variant: each alternative, with the discriminator declared as its first key.
  std::map<std::string, ObjectSchema> alternatives;
};

struct ObjectSchema::Impl {
  std::string doc;
  std::vector<KeySpec> keys;  ///< in declaration order
};

namespace detail {

/// The declarations behind an ObjectSchema (schema_json.cpp builds them from a document).
struct SchemaAccess {
  static std::vector<KeySpec>& keys(ObjectSchema& s) { return s.impl_->keys; }
  static const std::vector<KeySpec>& keys(const ObjectSchema& s) { return s.impl_->keys; }
};

/// Resolves the value `value` given for `spec` at `path` (schema_resolve.cpp).
nlohmann::json resolve_present(const KeySpec& spec, const nlohmann::json& value,
                               const std::string& path);

/// A variant's discriminator as a string key whose choices are the alternatives' names.
KeySpec discriminator_spec(const KeySpec& variant);

/// The kind's name in a schema document: "number", "free_object", ... (schema_json.cpp).
const char* kind_name(Kind kind);

/// "a number", "an array of 2 integers", ... (no unit).
std::string type_name(const KeySpec& spec);

}  // namespace detail
}  // namespace blast::config
