// blast::config — the `--describe` document: writing it, reading it back (hostile input),
// and the in-memory Describer.
#include "common/config/describe.hpp"

#include "common/config/messages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <stdexcept>

namespace blast::config {

using nlohmann::json;

namespace {

constexpr int kMaxJsonDepth = 64;      ///< nesting of the raw document
constexpr std::size_t kMaxModels = 64;  ///< models of one executable

[[noreturn]] void fail(const std::string& origin, const std::string& path,
                       const std::string& what) {
  throw ConfigError(path, fmt::format("{}: {}: {}", origin, path.empty() ? "the document" : path,
                                      what));
}

void expect(bool ok, const std::string& origin, const std::string& path, const char* expected,
            const json& got) {
  if (!ok)
    fail(origin, path, fmt::format("expected {}, got {} ({})", expected, detail::format_value(got),
                                   detail::kind_of(got)));
}

void only(const json& object, const std::string& origin, const std::string& path,
          const std::vector<std::string>& allowed) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string message = fmt::format("unknown member '{}'", it.key());
    if (const auto close = did_you_mean(it.key(), allowed))
      message += fmt::format("; did you mean '{}'?", *close);
    fail(origin, detail::child_path(path, it.key()), message);
  }
}

const json& required(const json& object, const std::string& origin, const std::string& path,
                     const char* name) {
  const auto it = object.find(name);
  if (it == object.end()) fail(origin, path, fmt::format("missing member '{}'", name));
  return *it;
}

std::vector<std::string> field_names(const json& writes, const std::string& origin,
                                     const std::string& path) {
  expect(writes.is_array() && writes.size() <= 8, origin, path,
         "an array of at most 8 field names", writes);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < writes.size(); ++i) {
    const std::string p = detail::element_path(path, i);
    const json& w = writes[i];
    expect(w.is_string() && !w.get_ref<const std::string&>().empty() &&
               w.get_ref<const std::string&>().size() < 32,
           origin, p, "a field name of 1 to 31 characters", w);
    out.push_back(w.get<std::string>());
  }
  return out;
}

ModelDescription model_from_json(const json& m, const std::string& origin,
                                 const std::string& path) {
  expect(m.is_object(), origin, path, "an object {doc, writes, order, keys}", m);
  only(m, origin, path, {"doc", "writes", "order", "checkpoint", "keys"});
  ModelDescription out;
  const json& doc = required(m, origin, path, "doc");
  expect(doc.is_string(), origin, detail::child_path(path, "doc"), "a string", doc);
  out.doc = doc.get<std::string>();
  out.writes = field_names(required(m, origin, path, "writes"), origin,
                           detail::child_path(path, "writes"));
  const json& order = required(m, origin, path, "order");
  expect(order.is_number_integer() && order.get<std::int64_t>() >= -1000000 &&
             order.get<std::int64_t>() <= 1000000,
         origin, detail::child_path(path, "order"), "an integer in [-1e6, 1e6]", order);
  out.order = order.get<std::int64_t>();
  if (m.contains("checkpoint")) {
    const json& checkpoint = m.at("checkpoint");
    expect(checkpoint.is_boolean(), origin, detail::child_path(path, "checkpoint"),
           "true or false", checkpoint);
    out.checkpoint = checkpoint.get<bool>();
  }
  // from_json names the path inside the keys document; say where that document is.
  out.keys = ObjectSchema::from_json(required(m, origin, path, "keys"),
                                     fmt::format("{}, {}", origin, detail::child_path(path, "keys")));
  return out;
}

}  // namespace

json description_to_json(const Description& description) {
  json models = json::object();
  for (const auto& [name, m] : description)
    models[name] = {{"doc", m.doc}, {"writes", m.writes}, {"order", m.order},
                    {"checkpoint", m.checkpoint}, {"keys", m.keys.to_json()}};
  return {{"blastsim_describe", kDescribeFormat}, {"models", std::move(models)}};
}

Description description_from_json(const json& document, const std::string& origin) {
  expect(document.is_object(), origin, "", "an object {\"blastsim_describe\": 1, \"models\": ...}",
         document);
  only(document, origin, "", {"blastsim_describe", "models"});
  const json& version = required(document, origin, "", "blastsim_describe");
  if (version != kDescribeFormat)
    fail(origin, "blastsim_describe",
         fmt::format("format {} is not the one this coupler reads ({})",
                     detail::format_value(version), kDescribeFormat));
  const json& models = required(document, origin, "", "models");
  expect(models.is_object() && !models.empty() && models.size() <= kMaxModels, origin, "models",
         "an object of 1 to 64 models", models);
  Description out;
  for (auto it = models.begin(); it != models.end(); ++it) {
    const std::string path = detail::child_path("models", it.key());
    if (it.key().empty() || it.key().size() > 64)
      fail(origin, path, "a model name has 1 to 64 characters");
    out.emplace(it.key(), model_from_json(*it, origin, path));
  }
  return out;
}

Description parse_description(std::string_view text, const std::string& origin) {
  json document;
  try {
    document = json::parse(text, [](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth) throw std::length_error("nested too deep");
      return true;
    });
  } catch (const std::exception& e) {
    std::string shown(text.substr(0, 60));
    throw ConfigError("", fmt::format("{}: the output is not a JSON document ({}); it begins "
                                      "with: {}",
                                      origin, e.what(), json(shown).dump()));
  }
  return description_from_json(document, origin);
}

bool describe_if_asked(int argc, const char* const* argv,
                       const std::function<Description()>& make) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) != "--describe") continue;
    std::cout << description_to_json(make()).dump(2) << '\n' << std::flush;
    return true;
  }
  return false;
}

InProcessDescriber::InProcessDescriber(std::map<std::string, Description> by_executable)
    : by_executable_(std::move(by_executable)) {}

Description InProcessDescriber::describe(const std::string& section,
                                         const std::string& executable,
                                         const std::vector<std::string>&) const {
  const auto it = by_executable_.find(executable);
  if (it != by_executable_.end()) return it->second;
  std::vector<std::string> known;
  for (const auto& [name, d] : by_executable_) known.push_back(name);
  const std::string key = section + ".executable";
  std::string message = fmt::format("{}: program '{}' is not one this test knows ({})", key,
                                    executable, detail::join(known, ", "));
  if (const auto close = did_you_mean(executable, known))
    message += fmt::format("; did you mean '{}'?", *close);
  throw ConfigError(key, message);
}

Description single_model(const std::string& name, std::vector<std::string> writes,
                         std::int64_t order, ObjectSchema keys) {
  std::string doc = keys.doc();
  Description d;
  d.emplace(name, ModelDescription{std::move(doc), std::move(writes), order, std::move(keys)});
  return d;
}

}  // namespace blast::config
