#pragma once
/// @file
/// Named counts in words, for the reasons of an unreachable contour: "joint a1 speed ×412, collision ×30".

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace laserseq::detail {

/// What was counted, and how often.
using NamedCounts = std::vector<std::pair<std::string, std::uint64_t>>;

/// Adds one to the count of `what` (appended when it is new: the order of first appearance is kept).
inline void count_one(NamedCounts& counts, const std::string& what) {
  const auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == what; });
  if (it == counts.end())
    counts.emplace_back(what, 1);
  else
    ++it->second;
}

/// "a ×3, b ×1": the counts most frequent first (ties in the order given), at most `top` of them (then
/// ", …"); empty when there are none.
inline std::string most_frequent_first(NamedCounts counts, std::size_t top = std::numeric_limits<std::size_t>::max()) {
  std::stable_sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (std::size_t i = 0; i < counts.size() && i < top; ++i)
    out += (i ? ", " : "") + counts[i].first + " ×" + std::to_string(counts[i].second);
  if (counts.size() > top) out += ", …";
  return out;
}

}  // namespace laserseq::detail
