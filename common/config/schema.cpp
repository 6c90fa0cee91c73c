// blast::config — ConfigError, Range and the declaration side of ObjectSchema.
// Resolving is in schema_resolve.cpp, the Markdown table in schema_document.cpp.
#include "common/config/schema.hpp"

#include "common/config/messages.hpp"
#include "common/config/schema_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace blast::config {

ConfigError::ConfigError(std::string path, const std::string& message)
    : std::runtime_error(message), path_(std::move(path)) {}

// --- Range ---------------------------------------------------------------------------------

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above = min_exclusive ? v > min : v >= min;
  const bool below = max_exclusive ? v < max : v <= max;
  return above && below;
}

std::string Range::describe() const {
  // An infinite bound is never attained: always written open.
  const bool open_low = min_exclusive || std::isinf(min);
  const bool open_high = max_exclusive || std::isinf(max);
  return fmt::format("{}{}, {}{}", open_low ? '(' : '[', detail::format_number(min),
                     detail::format_number(max), open_high ? ')' : ']');
}

// --- ObjectSchema: special members -----------------------------------------------------------

ObjectSchema::ObjectSchema(std::string doc) : impl_(std::make_unique<Impl>()) {
  impl_->doc = std::move(doc);
}
ObjectSchema::~ObjectSchema() = default;
ObjectSchema::ObjectSchema(const ObjectSchema& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
ObjectSchema& ObjectSchema::operator=(const ObjectSchema& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
ObjectSchema::ObjectSchema(ObjectSchema&&) noexcept = default;
ObjectSchema& ObjectSchema::operator=(ObjectSchema&&) noexcept = default;

const std::string& ObjectSchema::doc() const {
  return impl_->doc;
}

KeySpec detail::discriminator_spec(const KeySpec& variant) {
  KeySpec discriminator;
  discriminator.kind = Kind::String;
  discriminator.key = variant.discriminator;
  discriminator.choices = variant.choices;
  if (!variant.default_choice.empty()) discriminator.def = nlohmann::json(variant.default_choice);
  discriminator.doc =
      fmt::format("selects the kind of '{}'; each kind has its own keys", variant.key);
  return discriminator;
}

// --- ObjectSchema: declarations --------------------------------------------------------------

namespace {

/// A declared default must itself pass the checks it declares (a bug of ours otherwise).
[[maybe_unused]] bool default_is_valid(const KeySpec& spec) {
  const auto* def = std::get_if<nlohmann::json>(&spec.def);
  if (def == nullptr) return true;
  try {
    detail::resolve_present(spec, *def, spec.key);
    return true;
  } catch (const ConfigError&) {
    return false;
  }
}

[[maybe_unused]] bool is_declared(const std::vector<KeySpec>& keys, const std::string& key) {
  return std::any_of(keys.begin(), keys.end(), [&](const KeySpec& s) { return s.key == key; });
}

void add_key(std::vector<KeySpec>& keys, KeySpec spec) {
  assert(!spec.key.empty() && "a scene key needs a name");
  assert(!is_declared(keys, spec.key) && "scene key declared twice in one object");
  assert(default_is_valid(spec) && "the declared default fails the key's own checks");
  keys.push_back(std::move(spec));
}

KeySpec scalar(Kind kind, std::string key, Default def, std::string doc) {
  KeySpec spec;
  spec.kind = kind;
  spec.key = std::move(key);
  spec.def = std::move(def);
  spec.doc = std::move(doc);
  return spec;
}

}  // namespace

ObjectSchema& ObjectSchema::number(std::string key, Default def, std::string unit, Range range,
                                   std::string doc) {
  KeySpec spec = scalar(Kind::Number, std::move(key), std::move(def), std::move(doc));
  spec.unit = std::move(unit);
  spec.range = range;
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::integer(std::string key, Default def, Range range, std::string doc) {
  KeySpec spec = scalar(Kind::Integer, std::move(key), std::move(def), std::move(doc));
  spec.range = range;
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::string(std::string key, Default def, std::vector<std::string> choices,
                                   std::string doc) {
  KeySpec spec = scalar(Kind::String, std::move(key), std::move(def), std::move(doc));
  spec.choices = std::move(choices);
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::boolean(std::string key, Default def, std::string doc) {
  add_key(impl_->keys, scalar(Kind::Boolean, std::move(key), std::move(def), std::move(doc)));
  return *this;
}

ObjectSchema& ObjectSchema::vector(std::string key, Default def, std::size_t length,
                                   std::string unit, Range range, std::string doc, bool integers) {
  KeySpec spec = scalar(Kind::Vector, std::move(key), std::move(def), std::move(doc));
  spec.length = length;
  spec.unit = std::move(unit);
  spec.range = range;
  spec.integers = integers;
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::object(std::string key, ObjectSchema child, Presence presence) {
  KeySpec spec = scalar(Kind::Object, std::move(key), Required{}, child.doc());
  spec.presence = presence;
  spec.child = std::move(child);
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::variant(std::string key, std::string discriminator,
                                    std::map<std::string, ObjectSchema> alternatives,
                                    Presence presence, std::string default_choice,
                                    std::string doc) {
  assert(!alternatives.empty() && "a variant needs at least one alternative");
  assert((default_choice.empty() || alternatives.count(default_choice) == 1) &&
         "the default choice of a variant must be one of its alternatives");
  KeySpec spec = scalar(Kind::Variant, std::move(key), Required{}, std::move(doc));
  spec.presence = presence;
  spec.discriminator = std::move(discriminator);
  spec.default_choice = std::move(default_choice);
  for (const auto& [name, alternative] : alternatives) spec.choices.push_back(name);
  const std::string choice_doc = detail::discriminator_spec(spec).doc;
  for (auto& [name, alternative] : alternatives) {
    assert(!is_declared(alternative.impl_->keys, spec.discriminator) &&
           "a variant alternative must not declare the discriminator itself");
    // The discriminator becomes the first key of each alternative, fixed to its name, so
    // that unknown-key suggestions and the resolved object both include it.
    ObjectSchema with_discriminator(alternative.doc());
    with_discriminator.string(spec.discriminator, nlohmann::json(name), {name}, choice_doc);
    for (KeySpec& k : alternative.impl_->keys)
      with_discriminator.impl_->keys.push_back(std::move(k));
    spec.alternatives.emplace(name, std::move(with_discriminator));
  }
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::array(std::string key, ObjectSchema element, std::size_t min_count,
                                  std::string doc) {
  KeySpec spec = scalar(Kind::Array, std::move(key), Required{}, std::move(doc));
  spec.child = std::move(element);
  spec.min_count = min_count;
  add_key(impl_->keys, std::move(spec));
  return *this;
}

ObjectSchema& ObjectSchema::free_object(std::string key, std::string doc) {
  add_key(impl_->keys, scalar(Kind::FreeObject, std::move(key), Required{}, std::move(doc)));
  return *this;
}

ObjectSchema& ObjectSchema::strings(std::string key, Default def, std::string doc) {
  add_key(impl_->keys, scalar(Kind::Strings, std::move(key), std::move(def), std::move(doc)));
  return *this;
}

ObjectSchema& ObjectSchema::extend(const ObjectSchema& other) {
  for (const KeySpec& spec : other.impl_->keys) add_key(impl_->keys, spec);
  return *this;
}

std::vector<std::string> ObjectSchema::key_names() const {
  std::vector<std::string> names;
  for (const KeySpec& spec : impl_->keys) names.push_back(spec.key);
  return names;
}

}  // namespace blast::config
