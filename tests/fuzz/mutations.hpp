// Test support of the scene fuzz test: scenes mutated from the shipped ones (configs/**/*.json),
// reproducibly from a seed. A mutant is text, not a JSON value: some mutations (1e400, a key
// given twice, arrays nested 10^5 deep) cannot be held by a JSON value, so the mutated value
// holds a marker that the written text replaces.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace blast::fuzz {

/// The four families of mutation, in turn.
enum class Family { Value, Type, Structure, Nesting };

struct Mutant {
  std::string text;         ///< the scene file's text
  Family family = Family::Value;
  std::string description;  ///< what was changed where, for a failure's message
};

/// The scenes shipped under `configs` (every JSON file below it), by path.
std::vector<std::pair<std::filesystem::path, nlohmann::json>> shipped_scenes(
    const std::filesystem::path& configs);

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : random_(seed) {}

  /// `scene` with one mutation of `family`.
  Mutant mutate(const nlohmann::json& scene, Family family);

  /// `scene` with one number (not an integer) scaled by 0.5 to 2, and the description.
  std::pair<nlohmann::json, std::string> scale_a_number(const nlohmann::json& scene);

  std::size_t pick(std::size_t count);

 private:
  /// The JSON pointers of every value in `scene` below its top level.
  std::vector<nlohmann::json::json_pointer> paths(const nlohmann::json& scene,
                                                  bool containers_only);
  std::pair<nlohmann::json::json_pointer, std::string> member(const nlohmann::json& scene);
  void mutate_value(nlohmann::json& scene, Mutant& out);
  void mutate_type(nlohmann::json& scene, Mutant& out);
  void mutate_structure(nlohmann::json& scene, Mutant& out);
  void mutate_nesting(nlohmann::json& scene, Mutant& out);
  /// Replaces the value at `at` by raw text (written as is into the file).
  void set_raw(nlohmann::json& scene, const nlohmann::json::json_pointer& at, std::string raw);
  /// Adds to the object at `at` a second member named `key` (a key given twice).
  void add_duplicate(nlohmann::json& scene, const nlohmann::json::json_pointer& at,
                     const std::string& key, const nlohmann::json& value);

  std::mt19937_64 random_;
  std::vector<std::pair<std::string, std::string>> raw_;  ///< marker, text
};

}  // namespace blast::fuzz
