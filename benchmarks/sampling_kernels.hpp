#pragma once
// What the sampling and collision kernel benchmarks share: the counters of a SamplingStats, and sampling at
// points of every contour of the reference workpiece with a given filter chain.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <laserseq/sampling.hpp>
#include <string>

#include "reference_cell.hpp"

namespace laserseq::benchmarks {

/// The rejection breakdown of `st` as benchmark counters.
inline void report_sampling(benchmark::State& state, const sampling::SamplingStats& st) {
  const auto d = static_cast<double>(st.draws);
  state.counters["draws"] = d;
  state.counters["solutions"] = static_cast<double>(st.solutions);
  state.counters["valid_per_draw"] = st.valid_per_draw();
  state.counters["draws_valid_frac"] = st.valid_draw_fraction();
  state.counters["no_ik_frac"] = static_cast<double>(st.no_ik) / d;
  state.counters["outside_frac"] = static_cast<double>(st.outside_limits) / d;
  for (std::size_t i = 0; i < st.filter_count; ++i)
    state.counters["rej_" + std::string(st.filter_names[i])] = static_cast<double>(st.rejected[i]);
  state.counters["consistent"] = st.consistent() ? 1.0 : 0.0;
}

/// Samples `state.range(0)` draws at `points_per_contour` evenly spread points of every contour of `ref`
/// (0: every point) with the chain `make_filters()`, and reports the valid configurations per second, the
/// rejection breakdown and the points without a valid configuration.
// Times `cs` drawing up to 1,000 valid configurations at `kerf` per iteration (the typical-point kernel of
// bench_sampling and bench_collision) and reports the statistics.
template <class Sampler, class Policy>
void sample_at_point(benchmark::State& state, const Sampler& cs, const Pose& kerf, Policy& policy) {
  sampling::SamplingWorkspace<io::CellSystem> ws;
  sampling::SamplingStats total = cs.empty_stats();
  double sink = 0;
  for (auto _ : state) {
    total += cs.sample(kerf, 1000, 1000000, policy, ws,
                       [&sink](const io::CellSystem::Config& q, const sampling::RedundancySample&) { sink += q[0]; });
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(total.valid));
  report_sampling(state, total);
}

template <class MakeFilters>
void sample_reference_workpiece(benchmark::State& state, const ReferenceCell& ref, MakeFilters make_filters,
                                std::size_t points_per_contour) {
  using Config = io::CellSystem::Config;
  const auto draws_per_point = static_cast<std::uint64_t>(state.range(0));
  sampling::SamplingWorkspace<io::CellSystem> ws;
  sampling::SamplingStats total;
  std::size_t points = 0, dead_points = 0;
  double sink = 0;
  for (auto _ : state) {
    total = sampling::SamplingStats{};
    points = dead_points = 0;
    sampling::UniformSampler policy(7);
    for (const auto& c : ref.contours) {
      const sampling::ConfigurationSampler cs(
          ref.sys, sampling::RedundancyLimits::from(c.process(), ref.sys.scanner().limits()), make_filters());
      if (total.filter_count == 0) total = cs.empty_stats();
      const std::size_t n = points_per_contour == 0 ? c.size() : points_per_contour;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = points_per_contour == 0 ? k : k * c.size() / n;
        const auto st = cs.sample(c.frame(i), static_cast<std::size_t>(-1), draws_per_point, policy, ws,
                                  [&sink](const Config& q, const sampling::RedundancySample&) { sink += q[1]; });
        ++points;
        if (st.valid == 0) ++dead_points;
        total += st;
      }
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(total.valid) * static_cast<std::int64_t>(state.iterations()));
  report_sampling(state, total);
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_without_valid"] = static_cast<double>(dead_points);
}

}  // namespace laserseq::benchmarks
