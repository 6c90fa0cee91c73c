// blast::config — suggestions for mistyped keys and choices.
#include "common/config/schema.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string_view>

namespace blast::config {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Damerau-Levenshtein distance (optimal string alignment: insertions, deletions,
/// substitutions and transpositions of neighbours each cost 1).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

/// How far `candidate` is from `key` if it is worth suggesting, else nullopt.
std::optional<std::size_t> suggestion_distance(const std::string& key,
                                               const std::string& candidate) {
  constexpr std::size_t kMinPrefix = 3;
  const std::size_t distance = edit_distance(key, candidate);
  const std::size_t allowed = std::max<std::size_t>(2, key.size() / 3);
  // Not a suggestion when every character would change ('x' for 'dt').
  const bool close = distance <= allowed && distance < std::max(key.size(), candidate.size());
  // A shortened choice ('serial' for 'serial-explicit') is also worth suggesting.
  const bool prefix = std::min(key.size(), candidate.size()) >= kMinPrefix &&
                      (candidate.starts_with(key) || key.starts_with(candidate));
  if (close || prefix) return distance;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> did_you_mean(const std::string& key,
                                        const std::vector<std::string>& candidates) {
  const std::string wanted = lower(key);
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& candidate : candidates) {
    const auto distance = suggestion_distance(wanted, lower(candidate));
    if (distance && (!best || *distance < best_distance)) {
      best = candidate;
      best_distance = *distance;
    }
  }
  return best;
}

}  // namespace blast::config
