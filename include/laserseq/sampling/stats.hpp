#pragma once
/// @file
/// `SamplingStats`: what a configuration sampler's call did (draws, IK solutions, rejections per filter),
/// apart from the sampler so that result types can hold it without the sampler's templates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace laserseq::sampling {

/// What a `ConfigurationSampler::sample` call did. Draws and configurations are counted separately:
/// a draw is one redundancy sample; it yields zero to many IK solutions (configurations).
///
/// Identities (see `consistent()`):
/// - `draws == outside_limits + no_ik + draws_with_solutions`
/// - `solutions == valid + Σ rejected[i] + surplus`
/// Robot joint limits are enforced by the robot's IK itself (it appends only solutions inside them), so
/// a pose reachable only outside them counts as `no_ik`; a `JointLimitFilter` in the chain counts
/// violations of its own (e.g. tighter) limits.
struct SamplingStats {
  /// The most filters whose rejections are counted separately.
  static constexpr std::size_t kMaxFilters = 8;

  std::uint64_t draws = 0;                 ///< redundancy samples drawn
  std::uint64_t outside_limits = 0;        ///< draws the sampler placed outside the redundancy limits
  std::uint64_t no_ik = 0;                 ///< draws for which the robot has no IK solution
  std::uint64_t draws_with_solutions = 0;  ///< draws with at least one IK solution
  std::uint64_t draws_with_valid = 0;      ///< draws with at least one valid configuration
  std::uint64_t ik_truncated = 0;          ///< draws whose IK solutions overflowed the workspace's set
  std::uint64_t solutions = 0;             ///< IK solutions (configurations) found
  std::uint64_t valid = 0;                 ///< configurations every filter accepted (handed to the sink)
  std::uint64_t surplus = 0;               ///< solutions of the last draw left unchecked once K were found
  std::array<std::uint64_t, kMaxFilters> rejected{};         ///< configurations rejected, per filter
  std::array<std::string_view, kMaxFilters> filter_names{};  ///< the filters' names
  std::size_t filter_count = 0;                              ///< number of filters
  bool complete = false;                                     ///< true when K valid configurations were found

  /// All configurations rejected by a filter.
  [[nodiscard]] std::uint64_t rejected_total() const noexcept {
    std::uint64_t t = 0;
    for (std::size_t i = 0; i < filter_count; ++i) t += rejected[i];
    return t;
  }
  /// True when the counts add up (the identities in the class comment).
  [[nodiscard]] bool consistent() const noexcept {
    return draws == outside_limits + no_ik + draws_with_solutions &&
           solutions == valid + rejected_total() + surplus && draws_with_valid <= draws_with_solutions &&
           draws_with_solutions <= solutions;
  }
  /// The fraction of draws that gave at least one valid configuration (0 when nothing was drawn).
  [[nodiscard]] double valid_draw_fraction() const noexcept {
    return draws == 0 ? 0.0 : static_cast<double>(draws_with_valid) / static_cast<double>(draws);
  }
  /// Valid configurations per draw.
  [[nodiscard]] double valid_per_draw() const noexcept {
    return draws == 0 ? 0.0 : static_cast<double>(valid) / static_cast<double>(draws);
  }
  /// The draws after which `hopeless` may give up on a point.
  static constexpr std::uint64_t kHopelessDraws = 4096;
  /// True when at least `min_draws` draws gave no valid configuration and every one of them was rejected
  /// for the same reason (all outside the limits, all without IK, or every solution by the same filter):
  /// a point where nothing can be valid, which the whole draw budget would not change. A caller may stop
  /// drawing there and report the point (with these counts) at once.
  [[nodiscard]] bool hopeless(std::uint64_t min_draws = kHopelessDraws) const noexcept {
    if (draws < min_draws || valid > 0) return false;
    if (outside_limits == draws || no_ik == draws) return true;
    if (draws_with_solutions != draws) return false;
    for (std::size_t i = 0; i < filter_count; ++i)
      if (rejected[i] == solutions) return true;
    return false;
  }
  /// Adds the counts of another call with the same filters (`complete` becomes the conjunction).
  SamplingStats& operator+=(const SamplingStats& o) noexcept {
    draws += o.draws;
    outside_limits += o.outside_limits;
    no_ik += o.no_ik;
    draws_with_solutions += o.draws_with_solutions;
    draws_with_valid += o.draws_with_valid;
    ik_truncated += o.ik_truncated;
    solutions += o.solutions;
    valid += o.valid;
    surplus += o.surplus;
    for (std::size_t i = 0; i < kMaxFilters; ++i) rejected[i] += o.rejected[i];
    complete = complete && o.complete;
    return *this;
  }
};

}  // namespace laserseq::sampling
