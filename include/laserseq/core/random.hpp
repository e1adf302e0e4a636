#pragma once
/// @file
/// The random-number policy: every randomised step takes an explicit seed and owns its generator.
/// The generator and its distributions are defined here, not taken from <random>, whose distributions
/// differ between standard libraries: the same seed gives the same plan on every platform.

#include <cstdint>
#include <limits>

namespace laserseq {

namespace detail {
__extension__ typedef unsigned __int128 uint128;  // NOLINT: GCC/Clang extension, silenced for -Wpedantic
}  // namespace detail

/// xoshiro256** seeded through SplitMix64. Small, fast, and of good statistical quality.
/// Not thread-safe: give each thread its own generator (derive seeds with `Rng::split`).
class Rng {
 public:
  using result_type = std::uint64_t;

  /// A generator whose whole sequence is fixed by `seed`.
  explicit Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  /// Restarts the sequence from `seed`.
  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& s : s_) s = splitmix(x);
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  /// The next 64 random bits.
  result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t below(std::uint64_t n) noexcept {
    std::uint64_t x = (*this)();
    detail::uint128 m = static_cast<detail::uint128>(x) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        x = (*this)();
        m = static_cast<detail::uint128>(x) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Uniform integer in [lo, hi], lo <= hi.
  int uniform_int(int lo, int hi) noexcept {
    return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo) + 1));
  }

  /// Uniform double in [0, 1).
  double uniform01() noexcept { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform01(); }

  /// A seed for an independent stream `stream` derived from `seed`: use one per thread or per task so
  /// that results do not depend on how work is scheduled.
  static std::uint64_t split(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1));
    return splitmix(x);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4]{};
};

}  // namespace laserseq
