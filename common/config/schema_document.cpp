// blast::config — the Markdown table of an ObjectSchema: one row per declared key.
#include "common/config/messages.hpp"
#include "common/config/schema.hpp"
#include "common/config/schema_internal.hpp"

#include <fmt/format.h>

#include <cmath>

namespace blast::config {

using nlohmann::json;

namespace {

/// A cell of the table: '|' would end the cell early.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

void write_row(std::ostream& out, const std::vector<std::string>& cells) {
  out << '|';
  for (const std::string& c : cells) out << ' ' << cell(c) << " |";
  out << '\n';
}

std::string type_column(const KeySpec& spec) {
  switch (spec.kind) {
    case Kind::Vector:
      return fmt::format("{}[{}]", spec.integers ? "integer" : "number",
                         spec.length == 0 ? "" : std::to_string(spec.length));
    case Kind::Variant:
      return fmt::format("object, variant on '{}'", spec.discriminator);
    case Kind::Array:
      return "array of objects";
    case Kind::FreeObject:
      return "object, free-form";
    case Kind::Strings:
      return "string[]";
    default:
      return detail::kind_name(spec.kind);  // number, integer, string, boolean, object
  }
}

std::string default_text(const json& value) {
  if (!value.is_array()) return detail::format_value(value);
  std::vector<std::string> items;
  for (const json& item : value) items.push_back(detail::format_value(item));
  return fmt::format("[{}]", detail::join(items, ", "));
}

std::string presence_text(Presence presence) {
  switch (presence) {
    case Presence::Required:
      return "required";
    case Presence::Defaulted:
      return "defaults";
    case Presence::Optional:
      return "optional";
  }
  return "";
}

std::string default_column(const KeySpec& spec) {
  switch (spec.kind) {
    case Kind::Object:
    case Kind::Variant:
      return presence_text(spec.presence);
    case Kind::Array:
      return "[]";
    case Kind::FreeObject:
      return "{}";
    default:
      break;
  }
  const auto* def = std::get_if<json>(&spec.def);
  return def == nullptr ? "required" : default_text(*def);
}

std::string range_column(const KeySpec& spec) {
  const bool unbounded = std::isinf(spec.range.min) && std::isinf(spec.range.max);
  switch (spec.kind) {
    case Kind::Number:
    case Kind::Integer:
    case Kind::Vector:
      return unbounded ? "any" : spec.range.describe();
    case Kind::String:
      return spec.choices.empty() ? "any" : detail::join(spec.choices, ", ");
    case Kind::Boolean:
      return "true, false";
    case Kind::Array:
      return spec.min_count == 0 ? "" : fmt::format("at least {}", spec.min_count);
    default:
      return "";
  }
}

void write_key_row(std::ostream& out, const std::string& path, const KeySpec& spec) {
  write_row(out, {path, type_column(spec), default_column(spec), spec.unit, range_column(spec),
                  spec.doc});
}

}  // namespace

void ObjectSchema::document(std::ostream& out, const std::string& path) const {
  for (const KeySpec& spec : impl_->keys) {
    const std::string key_path = detail::child_path(path, spec.key);
    write_key_row(out, key_path, spec);
    if (spec.kind == Kind::Object) spec.child->document(out, key_path);
    if (spec.kind == Kind::Array) spec.child->document(out, key_path + "[]");
    if (spec.kind != Kind::Variant) continue;
    write_key_row(out, detail::child_path(key_path, spec.discriminator),
                  detail::discriminator_spec(spec));
    for (const auto& [name, alternative] : spec.alternatives) {
      const std::string alternative_path =
          fmt::format("{}({}={})", key_path, spec.discriminator, name);
      write_row(out, {alternative_path, "object", "", "", "", alternative.doc()});
      // The first key of an alternative is the discriminator, documented above.
      ObjectSchema shown = alternative;
      shown.impl_->keys.erase(shown.impl_->keys.begin());
      shown.document(out, alternative_path);
    }
  }
}

}  // namespace blast::config
