#pragma once
/// @file
/// The built-in `RedundancySampler` policies: uniform random, scrambled Halton and stratified (StratifiedGrid
/// for the pipeline).
/// Each generates points of [0, 1)^6 and places them with `RedundancyLimits::map_unit`.
/// All hold state and are not thread-safe: give each thread its own (seed with `Rng::split`).

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/sampling/concepts.hpp"
#include "laserseq/sampling/redundancy.hpp"

namespace laserseq::sampling {

/// Independent uniform points of [0, 1)^6 (hence uniform (α, β) over a box, uniform beam directions over
/// a cone, uniform Z_R and scanner joints). The sequence is fixed by the seed.
///
/// Example:
/// @code
/// laserseq::sampling::UniformSampler s(42);
/// laserseq::sampling::RedundancySample q = s.next(limits);
/// @endcode
class UniformSampler {
 public:
  /// A sampler whose sequence is fixed by `seed`.
  explicit UniformSampler(std::uint64_t seed = 0) noexcept : rng_(seed) {}
  /// The next point of [0, 1)^6.
  UnitPoint next_unit() noexcept {
    UnitPoint u;
    for (double& x : u) x = rng_.uniform01();
    return u;
  }
  /// The next sample inside `limits`.
  RedundancySample next(const RedundancyLimits& limits) noexcept { return limits.map_unit(next_unit()); }

 private:
  Rng rng_;
};

/// The Halton sequence in bases 2, 3, 5, 7, 11, 13, scrambled with random digit permutations (one per
/// dimension and digit position, drawn from the seed; Faure–Lemieux style random scrambling). Scrambling
/// removes the correlation of the plain sequence between dimensions of neighbouring prime bases while
/// keeping its low discrepancy. Point i is the scrambled radical inverse of i (i = 0, 1, …); digits beyond
/// double precision are folded into a precomputed tail, so a draw costs O(log i) integer operations.
///
/// Example:
/// @code
/// laserseq::sampling::HaltonSampler s(7);
/// for (int i = 0; i < 100; ++i) use(s.next(limits));
/// @endcode
class HaltonSampler {
 public:
  /// The bases of the six dimensions.
  static constexpr std::array<std::uint32_t, kRedundancyDim> kBases{2, 3, 5, 7, 11, 13};

  /// A sampler scrambled by `seed`, starting at point `start`.
  explicit HaltonSampler(std::uint64_t seed = 0, std::uint64_t start = 0) noexcept : index_(start) {
    Rng rng(seed);
    for (std::size_t d = 0; d < kRedundancyDim; ++d) {
      const std::uint32_t b = kBases[d];
      for (std::size_t k = 0; k < kDigits; ++k) {
        auto& p = perm_[d][k];
        for (std::uint32_t j = 0; j < kMaxBase; ++j) p[j] = static_cast<std::uint8_t>(j);
        for (std::uint32_t j = b - 1; j > 0; --j) std::swap(p[j], p[rng.below(j + 1)]);
      }
      // tail_[d][k]: the value of the digits k, k+1, … when they are all zero (each maps to perm(0)).
      const double inv = 1.0 / b;
      std::array<double, kDigits + 1> scale{};
      scale[0] = inv;
      for (std::size_t k = 1; k <= kDigits; ++k) scale[k] = scale[k - 1] * inv;
      tail_[d][kDigits] = 0.0;
      for (std::size_t k = kDigits; k-- > 0;) tail_[d][k] = tail_[d][k + 1] + perm_[d][k][0] * scale[k];
    }
  }

  /// The index of the next point.
  [[nodiscard]] std::uint64_t index() const noexcept { return index_; }

  /// The next point of [0, 1)^6.
  UnitPoint next_unit() noexcept {
    UnitPoint u;
    fill(u, std::make_index_sequence<kRedundancyDim>{});
    ++index_;
    return u;
  }
  /// The next sample inside `limits`.
  RedundancySample next(const RedundancyLimits& limits) noexcept { return limits.map_unit(next_unit()); }

 private:
  static constexpr std::size_t kDigits = 53;   // enough for base 2 at double precision
  static constexpr std::uint32_t kMaxBase = 16;
  static constexpr double kBelowOne = 1.0 - 0x1.0p-53;

  template <std::size_t... D>
  void fill(UnitPoint& u, std::index_sequence<D...>) const noexcept {
    ((u[D] = radical_inverse<D>(index_)), ...);
  }
  template <std::size_t D>
  [[nodiscard]] double radical_inverse(std::uint64_t i) const noexcept {
    constexpr std::uint64_t b = kBases[D];  // compile-time base: the divisions become multiplications
    constexpr double inv = 1.0 / static_cast<double>(b);
    double x = 0.0, f = inv;
    std::size_t k = 0;
    while (i != 0 && k < kDigits) {
      const std::uint64_t q = i / b;
      x += perm_[D][k][i - q * b] * f;
      i = q;
      f *= inv;
      ++k;
    }
    x += tail_[D][k];
    return x < kBelowOne ? x : kBelowOne;
  }

  std::array<std::array<std::array<std::uint8_t, kMaxBase>, kDigits>, kRedundancyDim> perm_{};
  std::array<std::array<double, kDigits + 1>, kRedundancyDim> tail_{};
  std::uint64_t index_ = 0;
};

/// Stratified sampling in batches of m² draws: (u0, u1) — the incidence angles — visit every cell of an
/// m × m grid once per batch (in random order, jittered inside the cell), and u2 … u5 (Z_R and the scanner
/// joints) form a Latin hypercube over the batch (each of m² strata hit once per dimension). The buffers
/// are allocated once, in the constructor; `next` never allocates. The grid size and the seed are both
/// required: the pipeline, which makes its samplers from a seed alone, takes `StratifiedGrid<m>`.
///
/// Example:
/// @code
/// laserseq::sampling::StratifiedSampler s(8, 3);   // batches of 64 draws
/// @endcode
class StratifiedSampler {
 public:
  /// A sampler with an m × m incidence grid (m >= 1; throws laserseq::Error otherwise or for m > 4096),
  /// seeded by `seed`.
  StratifiedSampler(std::uint32_t m, std::uint64_t seed) : m_(m), rng_(seed) {
    if (m < 1 || m > 4096) throw Error("StratifiedSampler: the grid size m must lie in [1, 4096]");
    n_ = m_ * m_;
    for (auto& p : perm_) p.resize(n_);
    pos_ = n_;
  }

  /// Draws per batch (m²).
  [[nodiscard]] std::uint32_t batch_size() const noexcept { return n_; }

  /// The next point of [0, 1)^6.
  UnitPoint next_unit() noexcept {
    if (pos_ == n_) shuffle();
    UnitPoint u;
    const std::uint32_t cell = perm_[0][pos_];
    const double inv_m = 1.0 / m_;
    u[0] = (static_cast<double>(cell % m_) + rng_.uniform01()) * inv_m;
    u[1] = (static_cast<double>(cell / m_) + rng_.uniform01()) * inv_m;
    const double inv_n = 1.0 / n_;
    for (std::size_t d = 2; d < kRedundancyDim; ++d)
      u[d] = (static_cast<double>(perm_[d - 1][pos_]) + rng_.uniform01()) * inv_n;
    ++pos_;
    for (double& x : u) x = x < kBelowOne ? x : kBelowOne;
    return u;
  }
  /// The next sample inside `limits`.
  RedundancySample next(const RedundancyLimits& limits) noexcept { return limits.map_unit(next_unit()); }

 private:
  static constexpr double kBelowOne = 1.0 - 0x1.0p-53;
  void shuffle() noexcept {
    for (auto& p : perm_) {
      for (std::uint32_t j = 0; j < n_; ++j) p[j] = j;
      for (std::uint32_t j = n_ - 1; j > 0; --j) std::swap(p[j], p[rng_.below(j + 1)]);
    }
    pos_ = 0;
  }
  std::uint32_t m_ = 1, n_ = 1, pos_ = 0;
  Rng rng_;
  std::array<std::vector<std::uint32_t>, 5> perm_;  // [0]: grid cells; [1..4]: strata of u2 … u5
};

/// `StratifiedSampler` with its grid size fixed at compile time, made from a seed alone — the form the
/// pipeline's sampling policy takes (sequencing::PlanSampler: `P(seed)`).
///
/// Example:
/// @code
/// laserseq::planning::BasicCellPlanning<laserseq::cost::MoveTime<9>, laserseq::sampling::StratifiedGrid<10>>
///     planning(cell, contours, options);   // batches of 100 draws per point and layer
/// @endcode
template <std::uint32_t M>
class StratifiedGrid : public StratifiedSampler {
  static_assert(M >= 1 && M <= 4096, "StratifiedGrid: the grid size M must lie in [1, 4096]");

 public:
  /// A sampler with an M × M incidence grid, seeded by `seed`.
  explicit StratifiedGrid(std::uint64_t seed = 0) : StratifiedSampler(M, seed) {}
};

static_assert(RedundancySampler<UniformSampler>);
static_assert(RedundancySampler<HaltonSampler>);
static_assert(RedundancySampler<StratifiedSampler>);
static_assert(RedundancySampler<StratifiedGrid<10>>);

}  // namespace laserseq::sampling
