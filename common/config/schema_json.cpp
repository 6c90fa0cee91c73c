// blast::config — an ObjectSchema as a JSON document and back (the keys a model prints with
// `EXE --describe`, common/config/describe.hpp). The format:
//   {"doc": "...", "keys": [KEY, ...]}, KEY = {"key", "kind", "doc", ...by kind}
// A document may come from a third party: every member is checked, the path of a mistake
// inside the document is named, and nesting and sizes are bounded.
#include "common/config/messages.hpp"
#include "common/config/schema.hpp"
#include "common/config/schema_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace blast::config {

using nlohmann::json;

namespace {

constexpr int kMaxDepth = 32;                 ///< objects, arrays and variants nested
constexpr std::size_t kMaxKeys = 1000;        ///< keys of one object
constexpr std::size_t kMaxChoices = 1000;     ///< choices of a string, alternatives of a variant
constexpr std::size_t kMaxLength = 1000000;   ///< vector length, array min_count
constexpr std::size_t kMaxKeyName = 64;       ///< characters of a key name
constexpr std::size_t kMaxText = 100000;      ///< characters of a doc or a unit

// --- to_json ---------------------------------------------------------------------------------

const char* presence_name(Presence p) {
  switch (p) {
    case Presence::Required:
      return "required";
    case Presence::Defaulted:
      return "defaulted";
    case Presence::Optional:
      return "optional";
  }
  return "";
}

json bound(double x) { return std::isinf(x) ? json(nullptr) : json(x); }

json range_json(const Range& r) {
  return {{"min", bound(r.min)},
          {"max", bound(r.max)},
          {"min_exclusive", r.min_exclusive},
          {"max_exclusive", r.max_exclusive}};
}

void put_default(json& out, const KeySpec& spec) {
  if (const auto* def = std::get_if<json>(&spec.def)) out["default"] = *def;
}

/// An alternative without the discriminator that ObjectSchema::variant put first.
json alternative_json(const ObjectSchema& alternative) {
  json doc = alternative.to_json();
  doc["keys"].erase(0);
  return doc;
}

json key_json(const KeySpec& spec) {
  json out = {{"key", spec.key}, {"kind", detail::kind_name(spec.kind)}, {"doc", spec.doc}};
  switch (spec.kind) {
    case Kind::Number:
      put_default(out, spec);
      out["unit"] = spec.unit;
      out["range"] = range_json(spec.range);
      break;
    case Kind::Integer:
      put_default(out, spec);
      out["range"] = range_json(spec.range);
      break;
    case Kind::String:
      put_default(out, spec);
      out["choices"] = spec.choices;
      break;
    case Kind::Boolean:
    case Kind::Strings:
      put_default(out, spec);
      break;
    case Kind::Vector:
      put_default(out, spec);
      out["length"] = spec.length;
      out["unit"] = spec.unit;
      out["range"] = range_json(spec.range);
      out["integers"] = spec.integers;
      break;
    case Kind::Object:
      out["presence"] = presence_name(spec.presence);
      out["schema"] = spec.child->to_json();
      break;
    case Kind::Variant:
      out["discriminator"] = spec.discriminator;
      out["presence"] = presence_name(spec.presence);
      out["default_choice"] = spec.default_choice;
      out["alternatives"] = json::object();
      for (const auto& [name, alternative] : spec.alternatives)
        out["alternatives"][name] = alternative_json(alternative);
      break;
    case Kind::Array:
      out["min_count"] = spec.min_count;
      out["schema"] = spec.child->to_json();
      break;
    case Kind::FreeObject:
      break;
  }
  return out;
}

// --- from_json: reading one member at a time -------------------------------------------------

/// Where in the document we are, and whom to blame.
struct Reader {
  const std::string& origin;
  int depth = 0;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(path, fmt::format("{}: {}: {}", origin, path.empty() ? "the document" : path,
                                        what));
  }

  void expect(bool ok, const std::string& path, const char* expected, const json& got) const {
    if (!ok)
      fail(path, fmt::format("expected {}, got {} ({})", expected, detail::format_value(got),
                             detail::kind_of(got)));
  }

  /// Refuses members other than `allowed` (a misspelt "defualt" would be silently lost).
  void only(const json& object, const std::string& path,
            const std::vector<std::string>& allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
      std::string message = fmt::format("unknown member '{}'", it.key());
      if (const auto close = did_you_mean(it.key(), allowed))
        message += fmt::format("; did you mean '{}'?", *close);
      else
        message += "; allowed: " + detail::join(allowed, ", ");
      fail(detail::child_path(path, it.key()), message);
    }
  }

  const json* member(const json& object, const std::string& name) const {
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
  }

  const json& required(const json& object, const std::string& path, const std::string& name) const {
    const json* m = member(object, name);
    if (m == nullptr) fail(path, fmt::format("missing member '{}'", name));
    return *m;
  }

  std::string text(const json& value, const std::string& path, std::size_t max_size) const {
    expect(value.is_string(), path, "a string", value);
    const auto& s = value.get_ref<const std::string&>();
    if (s.size() > max_size)
      fail(path, fmt::format("a string of {} characters; at most {} are allowed", s.size(),
                             max_size));
    return s;
  }

  std::string text_or(const json& object, const std::string& path, const std::string& name,
                      const std::string& fallback, std::size_t max_size = kMaxText) const {
    const json* m = member(object, name);
    return m == nullptr ? fallback : text(*m, detail::child_path(path, name), max_size);
  }

  bool flag_or(const json& object, const std::string& path, const std::string& name,
               bool fallback) const {
    const json* m = member(object, name);
    if (m == nullptr) return fallback;
    expect(m->is_boolean(), detail::child_path(path, name), "a boolean", *m);
    return m->get<bool>();
  }

  std::size_t count_or(const json& object, const std::string& path, const std::string& name,
                       std::size_t max) const {
    const json* m = member(object, name);
    if (m == nullptr) return 0;
    const std::string p = detail::child_path(path, name);
    expect(m->is_number_unsigned() || (m->is_number_integer() && m->get<std::int64_t>() >= 0), p,
           "a whole number >= 0", *m);
    const auto n = m->get<std::uint64_t>();
    if (n > max) fail(p, fmt::format("{} is absurdly large; at most {} is allowed", n, max));
    return static_cast<std::size_t>(n);
  }

  double bound_value(const json& range, const std::string& path, const char* name,
                     double unbounded) const {
    const json* m = member(range, name);
    if (m == nullptr || m->is_null()) return unbounded;
    const std::string p = detail::child_path(path, name);
    expect(m->is_number(), p, "a number or null", *m);
    const double x = m->get<double>();
    if (!std::isfinite(x)) fail(p, "a bound must be finite (null: unbounded)");
    return x;
  }

  Range range_or(const json& object, const std::string& path) const {
    const json* m = member(object, "range");
    if (m == nullptr) return Range::any();
    const std::string p = detail::child_path(path, "range");
    expect(m->is_object(), p, "an object", *m);
    only(*m, p, {"min", "max", "min_exclusive", "max_exclusive"});
    Range r;
    r.min = bound_value(*m, p, "min", -std::numeric_limits<double>::infinity());
    r.max = bound_value(*m, p, "max", std::numeric_limits<double>::infinity());
    r.min_exclusive = flag_or(*m, p, "min_exclusive", false);
    r.max_exclusive = flag_or(*m, p, "max_exclusive", false);
    if (r.min > r.max) fail(p, fmt::format("min {} above max {}", r.min, r.max));
    return r;
  }

  std::vector<std::string> choices_or(const json& object, const std::string& path) const {
    const json* m = member(object, "choices");
    if (m == nullptr) return {};
    const std::string p = detail::child_path(path, "choices");
    expect(m->is_array(), p, "an array of strings", *m);
    if (m->size() > kMaxChoices)
      fail(p, fmt::format("{} choices; at most {} are allowed", m->size(), kMaxChoices));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < m->size(); ++i)
      out.push_back(text((*m)[i], detail::element_path(p, i), kMaxText));
    return out;
  }

  Presence presence(const json& object, const std::string& path) const {
    const std::string p = detail::child_path(path, "presence");
    const std::string name = text(required(object, path, "presence"), p, kMaxKeyName);
    if (name == "required") return Presence::Required;
    if (name == "defaulted") return Presence::Defaulted;
    if (name == "optional") return Presence::Optional;
    fail(p, fmt::format("'{}' is not one of: required, defaulted, optional", name));
  }

  ObjectSchema document(const json& doc, const std::string& path);
  KeySpec key(const json& k, const std::string& path);
  void kind_members(KeySpec& spec, const json& k, const std::string& path);
  void variant_members(KeySpec& spec, const json& k, const std::string& path);
};

Kind kind_of_name(const Reader& r, const std::string& name, const std::string& path) {
  for (const Kind k : {Kind::Number, Kind::Integer, Kind::String, Kind::Boolean, Kind::Vector,
                       Kind::Object, Kind::Variant, Kind::Array, Kind::FreeObject, Kind::Strings})
    if (name == detail::kind_name(k)) return k;
  r.fail(path, fmt::format("'{}' is not a kind (number, integer, string, boolean, vector, "
                           "object, variant, array, free_object)",
                           name));
}

/// The members each kind may have besides key, kind and doc.
std::vector<std::string> members_of(Kind kind) {
  std::vector<std::string> base{"key", "kind", "doc"};
  std::vector<std::string> extra;
  switch (kind) {
    case Kind::Number:
      extra = {"default", "unit", "range"};
      break;
    case Kind::Integer:
      extra = {"default", "range"};
      break;
    case Kind::String:
      extra = {"default", "choices"};
      break;
    case Kind::Boolean:
    case Kind::Strings:
      extra = {"default"};
      break;
    case Kind::Vector:
      extra = {"default", "length", "unit", "range", "integers"};
      break;
    case Kind::Object:
      extra = {"presence", "schema"};
      break;
    case Kind::Variant:
      extra = {"discriminator", "presence", "default_choice", "alternatives"};
      break;
    case Kind::Array:
      extra = {"min_count", "schema"};
      break;
    case Kind::FreeObject:
      break;
  }
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

bool valid_key_name(const std::string& name) {
  return !name.empty() && name.size() <= kMaxKeyName &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-';
         });
}

void Reader::variant_members(KeySpec& spec, const json& k, const std::string& path) {
  spec.discriminator =
      text(required(k, path, "discriminator"), detail::child_path(path, "discriminator"),
           kMaxKeyName);
  if (!valid_key_name(spec.discriminator))
    fail(detail::child_path(path, "discriminator"), "not a key name ([A-Za-z0-9_-], 1 to 64)");
  spec.presence = presence(k, path);
  spec.default_choice = text_or(k, path, "default_choice", "", kMaxText);
  const std::string ap = detail::child_path(path, "alternatives");
  const json& alternatives = required(k, path, "alternatives");
  expect(alternatives.is_object() && !alternatives.empty(), ap, "a non-empty object",
         alternatives);
  if (alternatives.size() > kMaxChoices)
    fail(ap, fmt::format("{} alternatives; at most {}", alternatives.size(), kMaxChoices));
  std::map<std::string, ObjectSchema> parsed;
  for (auto it = alternatives.begin(); it != alternatives.end(); ++it) {
    const std::string p = detail::child_path(ap, it.key());
    ObjectSchema alternative = document(*it, p);
    const auto names = alternative.key_names();
    if (std::find(names.begin(), names.end(), spec.discriminator) != names.end())
      fail(p, fmt::format("declares the discriminator '{}' itself", spec.discriminator));
    parsed.emplace(it.key(), std::move(alternative));
  }
  if (!spec.default_choice.empty() && parsed.count(spec.default_choice) == 0)
    fail(detail::child_path(path, "default_choice"),
         fmt::format("'{}' is not one of the alternatives", spec.default_choice));
  // The same construction as a declaration in code (the discriminator first in each).
  ObjectSchema holder;
  holder.variant(spec.key, spec.discriminator, std::move(parsed), spec.presence,
                 spec.default_choice, spec.doc);
  spec = detail::SchemaAccess::keys(holder).front();
}

void Reader::kind_members(KeySpec& spec, const json& k, const std::string& path) {
  if (const json* def = member(k, "default")) spec.def = *def;
  spec.unit = text_or(k, path, "unit", "");
  spec.range = range_or(k, path);
  spec.choices = choices_or(k, path);
  spec.length = count_or(k, path, "length", kMaxLength);
  spec.integers = flag_or(k, path, "integers", false);
  spec.min_count = count_or(k, path, "min_count", kMaxLength);
  switch (spec.kind) {
    case Kind::Object:
      spec.presence = presence(k, path);
      [[fallthrough]];
    case Kind::Array:
      spec.child = document(required(k, path, "schema"), detail::child_path(path, "schema"));
      break;
    case Kind::Variant:
      variant_members(spec, k, path);
      break;
    default:
      break;
  }
}

KeySpec Reader::key(const json& k, const std::string& path) {
  expect(k.is_object(), path, "an object (a key)", k);
  KeySpec spec;
  spec.key = text(required(k, path, "key"), detail::child_path(path, "key"), kMaxKeyName);
  if (!valid_key_name(spec.key))
    fail(detail::child_path(path, "key"),
         fmt::format("'{}' is not a key name ([A-Za-z0-9_-], 1 to 64 characters)", spec.key));
  spec.kind = kind_of_name(
      *this, text(required(k, path, "kind"), detail::child_path(path, "kind"), kMaxKeyName),
      detail::child_path(path, "kind"));
  spec.doc = text(required(k, path, "doc"), detail::child_path(path, "doc"), kMaxText);
  only(k, path, members_of(spec.kind));
  kind_members(spec, k, path);
  if (std::holds_alternative<json>(spec.def)) {
    try {
      detail::resolve_present(spec, std::get<json>(spec.def), spec.key);
    } catch (const ConfigError& e) {
      fail(detail::child_path(path, "default"), fmt::format("fails its own checks: {}", e.what()));
    }
  }
  return spec;
}

ObjectSchema Reader::document(const json& doc, const std::string& path) {
  if (++depth > kMaxDepth) fail(path, fmt::format("nested deeper than {} levels", kMaxDepth));
  expect(doc.is_object(), path, "an object {\"doc\": ..., \"keys\": [...]}", doc);
  only(doc, path, {"doc", "keys"});
  ObjectSchema schema(text_or(doc, path, "doc", ""));
  const std::string kp = detail::child_path(path, "keys");
  const json& keys = required(doc, path, "keys");
  expect(keys.is_array(), kp, "an array of keys", keys);
  if (keys.size() > kMaxKeys)
    fail(kp, fmt::format("{} keys; at most {} are allowed", keys.size(), kMaxKeys));
  std::vector<KeySpec>& out = detail::SchemaAccess::keys(schema);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string p = detail::element_path(kp, i);
    KeySpec spec = key(keys[i], p);
    if (!seen.insert(spec.key).second)
      fail(detail::child_path(p, "key"), fmt::format("key '{}' declared twice", spec.key));
    out.push_back(std::move(spec));
  }
  --depth;
  return schema;
}

}  // namespace

json ObjectSchema::to_json() const {
  json keys = json::array();
  for (const KeySpec& spec : impl_->keys) keys.push_back(key_json(spec));
  return {{"doc", impl_->doc}, {"keys", std::move(keys)}};
}

ObjectSchema ObjectSchema::from_json(const json& document, const std::string& origin) {
  Reader reader{origin};
  return reader.document(document, "");
}

namespace detail {

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::Number:
      return "number";
    case Kind::Integer:
      return "integer";
    case Kind::String:
      return "string";
    case Kind::Boolean:
      return "boolean";
    case Kind::Vector:
      return "vector";
    case Kind::Object:
      return "object";
    case Kind::Variant:
      return "variant";
    case Kind::Array:
      return "array";
    case Kind::FreeObject:
      return "free_object";
    case Kind::Strings:
      return "strings";
  }
  return "";
}

}  // namespace detail

}  // namespace blast::config
