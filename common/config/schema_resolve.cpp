// blast::config — checking a user's JSON against an ObjectSchema and filling in defaults.
#include "common/config/messages.hpp"
#include "common/config/schema.hpp"
#include "common/config/schema_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace blast::config {

using detail::child_path;
using detail::element_path;
using detail::format_number;
using detail::format_value;
using detail::subject;
using nlohmann::json;

namespace {

/// Whole numbers from here on would not fit std::int64_t (2^63 is about 9.22e18).
constexpr double kLargestInteger = 9.0e18;

// --- describing what a key expects -----------------------------------------------------------

/// What is said about a key besides its type: its unit and its choices.
std::vector<std::string> notes(const KeySpec& spec) {
  std::vector<std::string> out;
  if (const std::string unit = detail::message_unit(spec.unit); !unit.empty()) out.push_back(unit);
  if (!spec.choices.empty()) out.push_back("one of: " + detail::join(spec.choices, ", "));
  return out;
}

/// "a number (s)", "a string (one of: a, b)".
std::string expectation(const KeySpec& spec) {
  const std::vector<std::string> n = notes(spec);
  const std::string type = detail::type_name(spec);
  return n.empty() ? type : fmt::format("{} ({})", type, detail::join(n, ", "));
}

/// What one element of a vector key expects: "a number (m)", "an integer".
std::string element_expectation(const KeySpec& spec) {
  const std::string unit = detail::message_unit(spec.unit);
  const std::string type = spec.integers ? "an integer" : "a number";
  return unit.empty() ? type : fmt::format("{} ({})", type, unit);
}

// --- the errors ------------------------------------------------------------------------------

[[noreturn]] void fail_type(const std::string& path, const std::string& expected, const json& got) {
  throw ConfigError(path, fmt::format("{}: expected {}, got {} ({})", subject(path), expected,
                                      format_value(got), detail::kind_of(got)));
}

[[noreturn]] void fail_missing(const KeySpec& spec, const std::string& path) {
  std::vector<std::string> what = notes(spec);
  what.insert(what.begin(), detail::type_name(spec));
  std::string message =
      fmt::format("missing required key '{}' ({})", path, detail::join(what, ", "));
  if (!spec.doc.empty()) message += ": " + spec.doc;
  throw ConfigError(path, message);
}

[[noreturn]] void fail_choice(const std::string& path, const std::string& value,
                              const std::vector<std::string>& choices) {
  std::string message =
      fmt::format("{}: '{}' is not one of: {}", subject(path), value, detail::join(choices, ", "));
  if (const auto close = did_you_mean(value, choices))
    message += fmt::format("; did you mean '{}'?", *close);
  throw ConfigError(path, message);
}

[[noreturn]] void fail_unknown_key(const std::vector<KeySpec>& keys, const std::string& key,
                                   const std::string& path) {
  std::vector<std::string> allowed;
  for (const KeySpec& spec : keys) allowed.push_back(spec.key);
  const std::string key_path = child_path(path, key);
  std::string message = fmt::format("unknown key '{}'", key_path);
  if (const auto close = did_you_mean(key, allowed)) {
    message += fmt::format("; did you mean '{}'?", child_path(path, *close));
  } else if (allowed.empty()) {
    message += fmt::format("; {} takes no keys", subject(path));
  } else {
    message += "; allowed keys: " + detail::join(allowed, ", ");
  }
  throw ConfigError(key_path, message);
}

// --- scalars ---------------------------------------------------------------------------------

/// A number, optionally whole, inside `spec.range`.
double checked_number(const KeySpec& spec, const json& value, const std::string& path,
                      const std::string& expected, bool whole) {
  if (!value.is_number()) fail_type(path, expected, value);
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    throw ConfigError(path,
                      fmt::format("{} must be a finite number, got {}", path, format_number(x)));
  }
  if (whole && x != std::trunc(x)) {
    throw ConfigError(path,
                      fmt::format("{} must be a whole number, got {}", path, format_number(x)));
  }
  if (whole && std::abs(x) >= kLargestInteger) {
    throw ConfigError(
        path, fmt::format("{} is too large for an integer, got {}", path, format_number(x)));
  }
  if (!spec.range.contains(x)) {
    const std::string unit = detail::message_unit(spec.unit);
    throw ConfigError(path, fmt::format("{} must be in {}{}, got {}", path, spec.range.describe(),
                                        unit.empty() ? "" : " " + unit, format_number(x)));
  }
  return x;
}

json number_json(double x, bool whole) {
  return whole ? json(static_cast<std::int64_t>(x)) : json(x);
}

json resolve_string(const KeySpec& spec, const json& value, const std::string& path) {
  if (!value.is_string()) fail_type(path, expectation(spec), value);
  const auto& text = value.get_ref<const std::string&>();
  if (!spec.choices.empty() &&
      std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
    fail_choice(path, text, spec.choices);
  }
  return value;
}

json resolve_vector(const KeySpec& spec, const json& value, const std::string& path) {
  if (!value.is_array()) fail_type(path, expectation(spec), value);
  if (spec.length != 0 && value.size() != spec.length) {
    throw ConfigError(path, fmt::format("{} must have {} elements, got {}: {}", path, spec.length,
                                        value.size(), format_value(value)));
  }
  json out = json::array();
  for (std::size_t i = 0; i < value.size(); ++i) {
    const double x = checked_number(spec, value[i], element_path(path, i),
                                    element_expectation(spec), spec.integers);
    out.push_back(number_json(x, spec.integers));
  }
  return out;
}

// --- objects ---------------------------------------------------------------------------------

json resolve_variant(const KeySpec& spec, const json& value, const std::string& path) {
  if (!value.is_object()) fail_type(path, "an object", value);
  const KeySpec discriminator = detail::discriminator_spec(spec);
  const std::string choice_path = child_path(path, spec.discriminator);
  std::string choice = spec.default_choice;
  if (const auto it = value.find(spec.discriminator); it != value.end()) {
    choice = resolve_string(discriminator, *it, choice_path).get<std::string>();
  } else if (choice.empty()) {
    fail_missing(discriminator, choice_path);
  }
  // Each alternative declares the discriminator as its first key (ObjectSchema::variant).
  return spec.alternatives.at(choice).resolve(value, path);
}

json resolve_array(const KeySpec& spec, const json& value, const std::string& path) {
  if (!value.is_array()) fail_type(path, "an array of objects", value);
  if (value.size() < spec.min_count) {
    throw ConfigError(
        path, fmt::format("{} must have at least {} element{}, got {}", path, spec.min_count,
                          spec.min_count == 1 ? "" : "s", value.size()));
  }
  json out = json::array();
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(spec.child->resolve(value[i], element_path(path, i)));
  }
  return out;
}

json resolve_strings(const KeySpec& spec, const json& value, const std::string& path) {
  if (!value.is_array()) fail_type(path, expectation(spec), value);
  for (std::size_t i = 0; i < value.size(); ++i)
    if (!value[i].is_string()) fail_type(element_path(path, i), "a string", value[i]);
  return value;
}

json resolve_free_object(const json& value, const std::string& path) {
  if (!value.is_object()) fail_type(path, "an object", value);
  return value;
}

/// The value of a key the user left out; nullopt: the key stays absent.
std::optional<json> resolve_absent(const KeySpec& spec, const std::string& path) {
  switch (spec.kind) {
    case Kind::Object:
    case Kind::Variant:
      if (spec.presence == Presence::Optional) return std::nullopt;
      if (spec.presence == Presence::Required) fail_missing(spec, path);
      return detail::resolve_present(spec, json::object(), path);
    case Kind::Array:
      return detail::resolve_present(spec, json::array(), path);
    case Kind::FreeObject:
      return json::object();
    default:
      break;
  }
  const auto* def = std::get_if<json>(&spec.def);
  if (def == nullptr) fail_missing(spec, path);
  return detail::resolve_present(spec, *def, path);
}

}  // namespace

// --- the entry points ------------------------------------------------------------------------

json detail::resolve_present(const KeySpec& spec, const json& value, const std::string& path) {
  switch (spec.kind) {
    case Kind::Number:
      return json(checked_number(spec, value, path, expectation(spec), false));
    case Kind::Integer:
      return number_json(checked_number(spec, value, path, expectation(spec), true), true);
    case Kind::String:
      return resolve_string(spec, value, path);
    case Kind::Boolean:
      if (!value.is_boolean()) fail_type(path, expectation(spec), value);
      return value;
    case Kind::Vector:
      return resolve_vector(spec, value, path);
    case Kind::Object:
      return spec.child->resolve(value, path);
    case Kind::Variant:
      return resolve_variant(spec, value, path);
    case Kind::Array:
      return resolve_array(spec, value, path);
    case Kind::FreeObject:
      return resolve_free_object(value, path);
    case Kind::Strings:
      return resolve_strings(spec, value, path);
  }
  return value;  // unreachable: every Kind is handled above
}

std::string detail::type_name(const KeySpec& spec) {
  switch (spec.kind) {
    case Kind::Number:
      return "a number";
    case Kind::Integer:
      return "an integer";
    case Kind::String:
      return "a string";
    case Kind::Boolean:
      return "a boolean";
    case Kind::Vector: {
      const char* elements = spec.integers ? "integers" : "numbers";
      return spec.length == 0 ? fmt::format("an array of {}", elements)
                              : fmt::format("an array of {} {}", spec.length, elements);
    }
    case Kind::Object:
    case Kind::Variant:
    case Kind::FreeObject:
      return "an object";
    case Kind::Array:
      return "an array of objects";
    case Kind::Strings:
      return "an array of strings";
  }
  return "a value";  // unreachable
}

json ObjectSchema::resolve(const json& input, const std::string& path) const {
  if (!input.is_object()) fail_type(path, "an object", input);
  for (auto it = input.begin(); it != input.end(); ++it) {
    const std::string& key = it.key();
    const bool declared = std::any_of(impl_->keys.begin(), impl_->keys.end(),
                                      [&](const KeySpec& s) { return s.key == key; });
    if (!declared) fail_unknown_key(impl_->keys, key, path);
  }
  json out = json::object();
  for (const KeySpec& spec : impl_->keys) {
    const std::string key_path = child_path(path, spec.key);
    if (const auto it = input.find(spec.key); it != input.end()) {
      out[spec.key] = detail::resolve_present(spec, *it, key_path);
    } else if (auto value = resolve_absent(spec, key_path)) {
      out[spec.key] = std::move(*value);
    }
  }
  return out;
}

}  // namespace blast::config
