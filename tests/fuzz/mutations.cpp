// Scenes mutated from the shipped ones: values, types, structure and nesting (mutations.hpp).
#include "tests/fuzz/mutations.hpp"

#include <algorithm>
#include <fstream>
#include <functional>

namespace blast::fuzz {

using nlohmann::json;
using Pointer = json::json_pointer;

namespace {

/// `depth` arrays nested around a 1, or objects {"a": ...} when `objects`.
std::string nested(std::size_t depth, bool objects) {
  std::string text;
  text.reserve(depth * 8);
  for (std::size_t i = 0; i < depth; ++i) text += objects ? "{\"a\": " : "[";
  text += "1";
  for (std::size_t i = 0; i < depth; ++i) text += objects ? "}" : "]";
  return text;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

}  // namespace

std::vector<std::pair<std::filesystem::path, json>> shipped_scenes(
    const std::filesystem::path& configs) {
  std::vector<std::pair<std::filesystem::path, json>> scenes;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(configs)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    scenes.emplace_back(entry.path(), json::parse(in));
  }
  std::sort(scenes.begin(), scenes.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return scenes;
}

std::size_t Mutator::pick(std::size_t count) {
  return std::uniform_int_distribution<std::size_t>(0, count - 1)(random_);
}

std::vector<Pointer> Mutator::paths(const json& scene, bool containers_only) {
  std::vector<Pointer> out;
  std::function<void(const json&, const Pointer&)> walk = [&](const json& v, const Pointer& at) {
    if (!at.empty() && (!containers_only || v.is_structured())) out.push_back(at);
    if (v.is_object())
      for (auto it = v.begin(); it != v.end(); ++it) walk(*it, at / it.key());
    if (v.is_array())
      for (std::size_t i = 0; i < v.size(); ++i) walk(v[i], at / i);
  };
  walk(scene, Pointer());
  return out;
}

void Mutator::set_raw(json& scene, const Pointer& at, std::string raw) {
  const std::string marker = "@@RAW" + std::to_string(raw_.size()) + "@@";
  scene[at] = marker;
  raw_.emplace_back("\"" + marker + "\"", std::move(raw));
}

void Mutator::add_duplicate(json& scene, const Pointer& at, const std::string& key,
                            const json& value) {
  const std::string marker = "@@KEY" + std::to_string(raw_.size()) + "@@";
  scene[at][marker] = value;
  raw_.emplace_back("\"" + marker + "\"", json(key).dump());
}

void Mutator::mutate_value(json& scene, Mutant& out) {
  const std::vector<Pointer> all = paths(scene, false);
  const Pointer at = all[pick(all.size())];
  static const std::vector<json> values{0,     -1,   1e308, -1e308, 1e-308, 1e-30,
                                        9223372036854775807LL, "NaN", "inf", "-Infinity", "",
                                        std::string(100, 'y'), std::string(5000, 'x'), "..",
                                        "../x", "/tmp/blast-fuzz-abs", "."};
  static const std::vector<std::string> raws{"1e400", "-1e400", "-0", "4.9e-324", "1e-400",
                                             "123456789012345678901234567890",
                                             "18446744073709551616", "-9223372036854775809"};
  const std::size_t choice = pick(values.size() + raws.size());
  if (choice < values.size()) {
    scene[at] = values[choice];
    out.description = at.to_string() + " = " + values[choice].dump().substr(0, 40);
  } else {
    set_raw(scene, at, raws[choice - values.size()]);
    out.description = at.to_string() + " = " + raws[choice - values.size()];
  }
}

void Mutator::mutate_type(json& scene, Mutant& out) {
  const std::vector<Pointer> all = paths(scene, false);
  const Pointer at = all[pick(all.size())];
  static const std::vector<json> values{1, 2.5, "x", true, false, nullptr, json::array(),
                                        json::object(), json::array({1, 2, 3}),
                                        json::object({{"a", 1}})};
  const json& value = values[pick(values.size())];
  scene[at] = value;
  out.description = at.to_string() + " = " + value.dump();
}

void Mutator::mutate_nesting(json& scene, Mutant& out) {
  const std::vector<Pointer> all = paths(scene, false);
  const Pointer at = all[pick(all.size())];
  static const std::size_t depths[] = {10, 1000, 100000};
  const std::size_t depth = depths[pick(3)];
  const bool objects = pick(4) == 0;
  set_raw(scene, at, nested(depth, objects));
  out.description = at.to_string() + " = " + std::to_string(depth) + (objects ? " objects" : " arrays") + " deep";
}

/// One member of a random object: the object's pointer and the key (none: an empty key).
std::pair<Pointer, std::string> Mutator::member(const json& scene) {
  std::vector<std::pair<Pointer, std::string>> members;
  for (const Pointer& at : paths(scene, true))
    if (scene[at].is_object())
      for (auto it = scene[at].begin(); it != scene[at].end(); ++it) members.emplace_back(at, it.key());
  for (auto it = scene.begin(); it != scene.end(); ++it) members.emplace_back(Pointer(), it.key());
  return members[pick(members.size())];
}

void Mutator::mutate_structure(json& scene, Mutant& out) {
  const auto [object, key] = member(scene);
  const std::string where = object.to_string() + "/" + key;
  std::vector<Pointer> arrays;
  for (const Pointer& at : paths(scene, true))
    if (scene[at].is_array()) arrays.push_back(at);
  switch (pick(arrays.empty() ? 6 : 8)) {
    case 0: scene[object].erase(key); out.description = "removed " + where; break;
    case 1: scene[object]["fuzz_unknown_key"] = 1; out.description = "unknown key in " + object.to_string(); break;
    case 2: add_duplicate(scene, object, key, scene[object][key]); out.description = "twice: " + where; break;
    case 3: {
      const json section = scene[object][key];
      for (int i = 0; i < 5; ++i) scene[object][key + "copy" + std::to_string(i)] = section;
      out.description = "five copies of " + where;
      break;
    }
    case 4: scene[object]["copy"] = scene[object][key]; out.description = "copied " + where + " to copy"; break;
    case 5: scene.erase(scene.begin()); out.description = "first section removed"; break;
    case 6: {
      const Pointer at = arrays[pick(arrays.size())];
      scene[at] = json::array();
      out.description = "emptied " + at.to_string();
      break;
    }
    default: {
      const Pointer at = arrays[pick(arrays.size())];
      const json element = scene[at].empty() ? json(0) : scene[at].back();
      const std::size_t grown = pick(2) == 0 ? scene[at].size() + 1 : 1000;
      while (scene[at].size() < grown) scene[at].push_back(element);
      out.description = "grew " + at.to_string() + " to " + std::to_string(grown);
    }
  }
}

Mutant Mutator::mutate(const json& original, Family family) {
  json scene = original;
  raw_.clear();
  Mutant out;
  out.family = family;
  switch (family) {
    case Family::Value: mutate_value(scene, out); break;
    case Family::Type: mutate_type(scene, out); break;
    case Family::Structure: mutate_structure(scene, out); break;
    case Family::Nesting: mutate_nesting(scene, out); break;
  }
  out.text = scene.dump(2);
  for (const auto& [marker, text] : raw_) replace_all(out.text, marker, text);
  return out;
}

std::pair<json, std::string> Mutator::scale_a_number(const json& original) {
  std::vector<Pointer> numbers;
  for (const Pointer& at : paths(original, false))
    if (original[at].is_number_float()) numbers.push_back(at);
  json scene = original;
  if (numbers.empty()) return {scene, "nothing"};
  static const double factors[] = {0.5, 0.8, 1.25, 2.0};
  const Pointer at = numbers[pick(numbers.size())];
  const double factor = factors[pick(4)];
  scene[at] = scene[at].get<double>() * factor;
  return {scene, at.to_string() + " *= " + std::to_string(factor)};
}

}  // namespace blast::fuzz
