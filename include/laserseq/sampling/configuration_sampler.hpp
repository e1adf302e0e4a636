#pragma once
/// @file
/// `ConfigurationSampler`: draws redundancy samples at a kerf frame, solves the robot IK for each and keeps
/// the configurations every filter accepts, until K are found or a draw budget is spent, counting why
/// draws and configurations were rejected.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling/concepts.hpp"
#include "laserseq/sampling/filters.hpp"
#include "laserseq/sampling/redundancy.hpp"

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

/// Per-thread scratch of a `ConfigurationSampler`: the robot IK solution set. Not thread-safe: one per
/// thread. Cheap to build (nothing is initialised), a few kB.
template <class System>
struct SamplingWorkspace {
  typename System::RobotSolutions solutions;  ///< IK output of the current draw
};

/// Samples valid configurations of a `RemoteLaserSystem`-like `System` (robot + 3-joint scanner) at kerf
/// frames. For each draw q_PS = [β, α, Z_R, φ1, φ2, δ] from the `RedundancySampler` policy, the beam frame
/// is `kinematics::beam_frame(kerf, {α, β, Z_R})`, the scanner joints (φ1, φ2, δ) fix the flange relative
/// to it, and the robot IK gives zero to many configurations; each is checked by `Filters` (a
/// `FilterChain`, in order), and the accepted ones go to the caller's sink. Every configuration handed
/// out puts the focus on the kerf origin with the beam inside the incidence limits.
///
/// Thread safety: immutable after construction (holds a pointer to the system, which must outlive it, and
/// the limits and filters by value); `sample` is `const` and reentrant — share one instance between threads,
/// with one sampler policy object and one `SamplingWorkspace` per thread. The hot loop allocates nothing
/// and makes no virtual call (the sink and the filters are template parameters); `collect` appends to a
/// `std::vector`, so reserve it to avoid reallocations.
///
/// Example:
/// @code
/// auto sys = laserseq::io::make_system(laserseq::io::default_cell());
/// using Sys = decltype(sys);
/// laserseq::sampling::ConfigurationSampler cs(sys, laserseq::sampling::RedundancyLimits::from(
///     laserseq::geometry::ProcessData{}, sys.scanner().limits()));
/// laserseq::sampling::UniformSampler policy(42);
/// laserseq::sampling::SamplingWorkspace<Sys> ws;
/// std::vector<Sys::Config> out;
/// auto stats = cs.collect(kerf, 10, 10000, policy, ws, out);   // up to 10 valid configurations
/// @endcode
template <class System, class Filters = FilterChain<>>
class ConfigurationSampler {
 public:
  static_assert(System::kScannerDof == 3, "ConfigurationSampler: the scanner must have the joints (φ1, φ2, δ)");
  using Config = typename System::Config;  ///< a whole configuration (robot then scanner joints)
  /// Slack (rad or m) with which a drawn sample must lie inside the limits: absorbs the rounding of the
  /// cone mapping at its rim.
  static constexpr double kAdmitTolerance = 1e-12;
  static_assert(ValidityChecker<Filters, Config>, "ConfigurationSampler: Filters must be a ValidityChecker");

  /// A sampler for `system` (kept by reference) within `limits`, with `filters`. Throws laserseq::Error for
  /// invalid limits or more than `SamplingStats::kMaxFilters` filters.
  ConfigurationSampler(const System& system, const RedundancyLimits& limits, Filters filters = Filters())
      : system_(&system), limits_(limits), filters_(std::move(filters)) {
    limits_.validate("ConfigurationSampler limits");
    static_assert(Filters::kSize <= SamplingStats::kMaxFilters, "ConfigurationSampler: too many filters");
  }

  /// The system.
  [[nodiscard]] const System& system() const noexcept { return *system_; }
  /// The redundancy limits.
  [[nodiscard]] const RedundancyLimits& limits() const noexcept { return limits_; }
  /// The filters.
  [[nodiscard]] const Filters& filters() const noexcept { return filters_; }

  /// Draws until `k` valid configurations were found at `kerf` (world frame) or `max_draws` draws were
  /// made; calls `sink(const Config&, const RedundancySample&)` for each valid one (exactly min(k, found)
  /// calls) and returns the statistics. Does not throw unless the sink does.
  template <RedundancySampler S, class Sink>
  SamplingStats sample(const Pose& kerf, std::size_t k, std::uint64_t max_draws, S& sampler,
                       SamplingWorkspace<System>& ws, Sink&& sink) const {
    SamplingStats st = empty_stats();
    auto& sols = ws.solutions;
    while (st.valid < k && st.draws < max_draws) {
      ++st.draws;
      const RedundancySample s = sampler.next(limits_);
      if (!limits_.admits(s, kAdmitTolerance)) {
        ++st.outside_limits;
        continue;
      }
      sols.clear();
      system_->inverse(kinematics::beam_frame(kerf, s.incidence()), s.scanner, sols);
      if (sols.overflowed()) ++st.ik_truncated;
      if (sols.empty()) {
        ++st.no_ik;
        continue;
      }
      ++st.draws_with_solutions;
      st.solutions += sols.size();
      bool any = false;
      for (std::size_t i = 0; i < sols.size(); ++i) {
        if (st.valid == k) {
          st.surplus += sols.size() - i;
          break;
        }
        Config q;
        q << sols[i], s.scanner;
        if constexpr (Filters::kSize > 0) {
          const std::size_t bad = filters_.first_rejecting(q);
          if (bad != Filters::kSize) {
            ++st.rejected[bad];
            continue;
          }
        }
        ++st.valid;
        any = true;
        sink(static_cast<const Config&>(q), s);
      }
      if (any) ++st.draws_with_valid;
    }
    st.complete = st.valid >= k;
    return st;
  }

  /// `sample` appending the valid configurations to `out`.
  template <RedundancySampler S>
  SamplingStats collect(const Pose& kerf, std::size_t k, std::uint64_t max_draws, S& sampler,
                        SamplingWorkspace<System>& ws, std::vector<Config>& out) const {
    return sample(kerf, k, max_draws, sampler, ws,
                  [&out](const Config& q, const RedundancySample&) { out.push_back(q); });
  }

  /// Statistics with nothing counted yet and this sampler's filter names (a starting point for `+=`).
  [[nodiscard]] SamplingStats empty_stats() const noexcept {
    SamplingStats st;
    st.filter_count = Filters::kSize;
    std::size_t i = 0;
    for (const std::string_view n : filters_.names()) st.filter_names[i++] = n;
    st.complete = true;
    return st;
  }

 private:
  const System* system_;
  RedundancyLimits limits_;
  Filters filters_;
};

}  // namespace laserseq::sampling
