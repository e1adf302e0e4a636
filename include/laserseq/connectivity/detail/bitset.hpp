#pragma once
// Private: operations on the fixed-width bit sets (one per ladder node, one bit per entry or exit).

#include <bit>
#include <cstddef>
#include <cstdint>

namespace laserseq::connectivity::detail {

/// 64-bit words needed for n bits.
constexpr std::size_t words_for(std::size_t n) noexcept { return (n + 63) / 64; }

/// True when every bit of a is set in b.
inline bool subset(const std::uint64_t* a, const std::uint64_t* b, std::size_t w) noexcept {
  for (std::size_t i = 0; i < w; ++i)
    if ((a[i] & ~b[i]) != 0) return false;
  return true;
}
/// b |= a.
inline void unite(std::uint64_t* b, const std::uint64_t* a, std::size_t w) noexcept {
  for (std::size_t i = 0; i < w; ++i) b[i] |= a[i];
}
/// True when a bit is set.
inline bool any(const std::uint64_t* a, std::size_t w) noexcept {
  for (std::size_t i = 0; i < w; ++i)
    if (a[i] != 0) return true;
  return false;
}
/// True when a == b.
inline bool equal(const std::uint64_t* a, const std::uint64_t* b, std::size_t w) noexcept {
  for (std::size_t i = 0; i < w; ++i)
    if (a[i] != b[i]) return false;
  return true;
}
/// The number of bits set.
inline std::size_t count(const std::uint64_t* a, std::size_t w) noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < w; ++i) n += static_cast<std::size_t>(std::popcount(a[i]));
  return n;
}
/// Bit i.
inline bool test(const std::uint64_t* a, std::size_t i) noexcept { return ((a[i / 64] >> (i % 64)) & 1u) != 0; }
/// Sets bit i.
inline void set(std::uint64_t* a, std::size_t i) noexcept { a[i / 64] |= std::uint64_t{1} << (i % 64); }

}  // namespace laserseq::connectivity::detail
