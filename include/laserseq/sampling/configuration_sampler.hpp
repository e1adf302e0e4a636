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
#include "laserseq/sampling/stats.hpp"

namespace laserseq::sampling {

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
