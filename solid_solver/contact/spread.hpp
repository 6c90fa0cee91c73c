// blast::solid::contact — room for new entries in an array kept in its order (the candidate
// pairs after a split pass, docs/CONTACT.md §3): the pairs' arrays are indexed by the pair,
// and the pairs a split pass adds go in among the old ones, each row's after its old ones.
// Moving the old entries up in place (one backward sweep, chunks between the insertions)
// costs a memmove of the entries after the first insertion, in place of a new array and a
// scatter of every entry through an index map.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::contact {

/// Spreads `v` so that the indices `added` (increasing, into the result of v.size() +
/// added.size() entries) hold `fill` and the old entries the others, in their order: the
/// old entry k goes to k + (the number of added indices before its new place).
template <class T>
void spread(std::vector<T>& v, std::span<const std::int32_t> added, const T& fill) {
  const std::size_t old = v.size();
  v.resize(old + added.size());
  std::size_t end = old;  // the old entries [0, end) are not moved yet
  for (std::size_t j = added.size(); j-- > 0;) {
    const auto at = static_cast<std::size_t>(added[j]);
    assert(at >= j && (j + 1 == added.size() || at < static_cast<std::size_t>(added[j + 1])));
    const std::size_t from = at - j;  // the old entries from here go after the insertion
    assert(from <= end);
    std::move_backward(v.begin() + static_cast<std::ptrdiff_t>(from),
                       v.begin() + static_cast<std::ptrdiff_t>(end),
                       v.begin() + static_cast<std::ptrdiff_t>(end + j + 1));
    v[at] = fill;
    end = from;
  }
}

}  // namespace blast::solid::contact
