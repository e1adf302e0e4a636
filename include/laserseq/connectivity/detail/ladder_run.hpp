#pragma once
// Private: one build of the ladder graph (see connectivity/ladder.hpp for the method).

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <numbers>
#include <sstream>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "laserseq/connectivity/detail/bitset.hpp"
#include "laserseq/connectivity/detail/motion.hpp"
#include "laserseq/connectivity/detail/path.hpp"
#include "laserseq/connectivity/ladder.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling/configuration_sampler.hpp"
#include "laserseq/sampling/redundancy.hpp"

namespace laserseq::connectivity::detail {

/// One build: the motion model, the sampler and the two sweeps. Made and used by one `LadderBuilder::build`;
/// with two threads the two sweeps run at once, each on its own scratch.
template <class System, class Filters, class Policy>
class LadderRun {
 public:
  using Config = typename System::Config;
  using Model = MotionModel<System, Filters>;
  using Result = ContourConnectivity<System>;
  using Layer = LayerData<Config>;
  static constexpr int kRobotDof = System::kRobotDof;
  static constexpr std::size_t kNoLayer = ContourReport::npos;

  LadderRun(const System& sys, const LadderOptions& opt, const Filters& filters, const geometry::Contour& contour,
            std::uint64_t seed)
      : opt_(opt),
        contour_(contour),
        limits_(sampling::RedundancyLimits::from(contour.process(), sys.scanner().limits())),
        model_(std::make_shared<Model>(sys, make_path(contour, opt.layer_spacing, opt.resolution), limits_, filters,
                                       opt.speed_tolerance)),
        sampler_(sys, limits_, filters),
        seed_(seed) {}

  Result run(std::span<const Config> entries, std::span<const Config> exits, unsigned threads,
             const StopCondition& stop) {
    const auto t0 = std::chrono::steady_clock::now();
    const PathSamples& path = model_->path();
    const std::size_t last = path.layers() - 1;  // >= 2
    const std::size_t m = last / 2;              // the meeting layer, in [1, last − 1]
    Result r;
    r.matrix_ = Reachability(entries.size(), exits.size());
    r.oracle_ = model_;
    ContourReport& rep = r.report_;
    rep.layers = path.layers();
    rep.meet_layer = m;
    rep.check_points = path.size();

    Side fwd(+1, words_for(entries.size()));
    Side bwd(-1, words_for(exits.size()));
    fwd.layers.push_back(endpoint_layer(entries, 0, "entry", fwd, rep.invalid_entries));
    bwd.layers.push_back(endpoint_layer(exits, last, "exit", bwd, rep.invalid_exits));
    if (entries.empty()) fwd.died = 0;  // nothing to propagate
    if (exits.empty()) bwd.died = last;
    // Each sweep asks `stop` before every layer; `interrupted` is written by one sweep at a time only
    // through the atomic flag below, and read after both have finished.
    std::atomic<int> interrupted{static_cast<int>(Interruption::kNone)};
    auto stopped = [&] {
      if (interrupted.load(std::memory_order_relaxed) != static_cast<int>(Interruption::kNone)) return true;
      const Interruption why = stop.check();
      if (why == Interruption::kNone) return false;
      interrupted.store(static_cast<int>(why), std::memory_order_relaxed);
      return true;
    };
    auto sweep_fwd = [&] {
      for (std::size_t g = 1; g < m && fwd.died == kNoLayer && !stopped(); ++g) step(fwd, g);
    };
    auto sweep_bwd = [&] {
      for (std::size_t g = last - 1; g > m && bwd.died == kNoLayer && !stopped(); --g) step(bwd, g);
    };
    if (threads >= 2) {
      // The exit side on a second thread, joined on every path (also when the entry side throws).
      std::exception_ptr error;
      {
        std::jthread worker([&] {
          try {
            sweep_bwd();
          } catch (...) {
            error = std::current_exception();
            interrupted.store(static_cast<int>(Interruption::kCancelled), std::memory_order_relaxed);
          }
        });
        try {
          sweep_fwd();
        } catch (...) {
          interrupted.store(static_cast<int>(Interruption::kCancelled), std::memory_order_relaxed);
          worker.join();
          throw;
        }
      }
      if (error) std::rethrow_exception(error);
    } else {
      sweep_fwd();
      sweep_bwd();
    }
    if (!stopped() && fwd.died == kNoLayer && bwd.died == kNoLayer) meet(fwd, bwd, m, r);
    if (const auto why = static_cast<Interruption>(interrupted.load()); why != Interruption::kNone) {
      Result cut = Result::interrupted_result(why);
      cut.report_.reason = std::string("stopped while building (") + to_string(why) + ")";
      cut.report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return cut;
    }

    for (const Side* s : {&fwd, &bwd}) {
      rep.sampled += s->sampled;
      rep.continued += s->continued;
      rep.edges_tested += s->edges_tested;
      rep.edges_valid += s->edges_valid;
      for (const auto& l : s->layers) rep.nodes += l.nodes.size();
    }
    rep.nodes += r.meet_f_.nodes.size();
    rep.finite_pairs = r.matrix_.finite_pairs();
    if (rep.finite_pairs == 0) {
      if (entries.empty() || exits.empty()) {
        rep.cut_layer = entries.empty() ? 0 : last;
        rep.reason = entries.empty() ? "no entry configuration given" : "no exit configuration given";
      } else if (fwd.died != kNoLayer) {
        rep.cut_layer = fwd.died;
        rep.reason = fwd.reason;
      } else if (bwd.died != kNoLayer) {
        rep.cut_layer = bwd.died;
        rep.reason = bwd.reason;
      } else {
        rep.cut_layer = m;
        rep.reason = meet_reason_;
      }
    }
    r.fwd_ = std::move(fwd.layers);
    r.bwd_ = std::move(bwd.layers);
    r.words_f_ = fwd.words;
    r.words_b_ = bwd.words;
    rep.bytes = path.bytes() + r.meet_f_.bytes() + r.meet_b_.bytes() +
                r.bridges_.capacity() * sizeof(std::pair<std::uint32_t, std::uint32_t>);
    for (const auto* side : {&r.fwd_, &r.bwd_})
      for (const auto& l : *side) rep.bytes += l.bytes();
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  // One sweep: the entry side (dir +1, bits over entries) or the exit side (dir −1, bits over exits).
  struct Side {
    Side(int d, std::size_t w) : dir(d), words(w) {}
    int dir;
    std::size_t words;
    std::vector<Layer> layers;
    std::size_t died = kNoLayer;
    std::string reason;
    std::size_t sampled = 0, continued = 0, edges_tested = 0, edges_valid = 0;
  };
  struct Candidate {
    Config q;
    std::uint32_t origin;  // index of the continued node in its source layer, kNone for a sample or a hub
    std::uint8_t side;     // 0: continued from the entry side's layer, 1: from the exit side's (meeting layer)
  };
  // Scratch of one sweep (the two may run at once). A few kB of IK solutions, vectors reused across layers.
  struct Scratch {
    typename System::RobotSolutions sols;
    sampling::SamplingWorkspace<System> ws;
    std::vector<Candidate> cands, held;
    std::vector<std::uint32_t> order;
    std::vector<std::size_t> counts;
    std::vector<std::uint64_t> bits, all;
    std::vector<std::uint32_t> hints;
    std::vector<std::pair<std::array<std::int64_t, kRobotDof>, std::uint32_t>> keys;
    std::vector<char> keep;
    typename Model::EdgeScratch edge;
  };

  [[nodiscard]] std::string where() const { return "LadderBuilder::build: contour \"" + contour_.id() + "\""; }
  [[nodiscard]] std::string at_layer(std::size_t g) const {
    std::ostringstream s;
    s << "layer " << g << " (σ " << model_->path().layer_sigma(g) << ")";
    return s.str();
  }
  [[nodiscard]] std::string describe(const FailureCounts& f) const {
    return f.describe(kRobotDof, System::kDof, filter_names(model_->filters()));
  }

  // Layer 0 (entries) or the last (exits): the configurations as given, bit k of node k set when it is valid.
  Layer endpoint_layer(std::span<const Config> qs, std::size_t g, const char* what, Side& side,
                       std::size_t& invalid) const {
    const PathSamples& path = model_->path();
    Layer l;
    l.layer = g;
    l.check = path.layer[g];
    l.nodes.assign(qs.begin(), qs.end());
    l.bits.assign(qs.size() * side.words, 0);
    l.hints.assign(qs.size() * kHints, kNone);
    FailureCounts fails;
    for (std::size_t k = 0; k < qs.size(); ++k) {
      if (!qs[k].allFinite()) throw Error(where() + ": " + what + " " + std::to_string(k) + " is not finite");
      double err = 0;
      const Verdict v = model_->check(qs[k], l.check, opt_.focus_tolerance, err);
      if (!v.ok && v.kind == FailureKind::kFocus) {
        std::ostringstream s;
        s << where() << ": " << what << " " << k << ": the focus is " << err * 1e3
          << " mm from the contour point at σ " << path.sigma(l.check) << " (tolerance "
          << opt_.focus_tolerance * 1e3 << " mm)";
        throw Error(s.str());
      }
      if (v.ok) {
        set(&l.bits[k * side.words], k);
      } else {
        ++invalid;
        fails.add(v);
      }
    }
    if (!qs.empty() && invalid == qs.size()) {
      side.died = g;
      side.reason = std::string("no valid ") + what + " configuration at " + at_layer(g) + ": " + describe(fails);
    }
    return l;
  }

  // Source nodes with some bit, most bits first (ties by index).
  static void sorted_sources(const Layer& src, std::size_t words, Scratch& s) {
    s.order.clear();
    s.counts.assign(src.nodes.size(), 0);
    for (std::size_t i = 0; i < src.nodes.size(); ++i) {
      s.counts[i] = count(&src.bits[i * words], words);
      if (s.counts[i] != 0) s.order.push_back(static_cast<std::uint32_t>(i));
    }
    std::stable_sort(s.order.begin(), s.order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return s.counts[a] > s.counts[b]; });
  }

  // Appends the continuations of `src`'s nodes (robot translated; robot held) at check point kb, in source
  // order (most bits first).
  void continue_from(const Layer& src, std::size_t words, std::size_t kb, std::uint8_t side, Scratch& s,
                     std::vector<Candidate>& out, FailureCounts& fails, std::size_t& continued) const {
    sorted_sources(src, words, s);
    const double dt = model_->dt(src.check, kb);
    const Vec3 shift = model_->path().point(kb) - model_->path().point(src.check);
    Config q = Config::Zero();
    std::vector<Candidate>& held = s.held;
    held.clear();
    auto keep = [&](const Verdict& v, std::uint32_t a, std::vector<Candidate>& to) {
      if (!v.ok) {
        fails.add(v);
        return;
      }
      to.push_back({q, a, side});
      ++continued;
    };
    for (const std::uint32_t a : s.order) {
      const Config& qa = src.nodes[a];
      // Translated ones first, then the held ones: when both fall in one cell the merge keeps the one that
      // follows the contour (small moves add up over the layers instead of being merged away), and the cap
      // drops held ones first.
      if (opt_.translate) {
        Pose spot = model_->system().forward(qa);
        spot.translation() += shift;
        s.sols.clear();
        model_->system().inverse(spot, qa.template tail<3>(), s.sols);
        // The solution nearest qa, if every joint can make the step.
        double best = 1.0;
        std::size_t bi = s.sols.size();
        for (std::size_t i = 0; i < s.sols.size(); ++i) {
          double d = 0;
          for (int j = 0; j < kRobotDof; ++j)
            d = std::max(d, std::abs(s.sols[i][j] - qa[j]) / (model_->vmax(j) * dt));
          if (d < best) {
            best = d;
            bi = i;
          }
        }
        if (bi == s.sols.size())
          fails.add(Verdict::fail(FailureKind::kNoSolution));
        else if (!opt_.hold || s.sols[bi] != qa.template head<kRobotDof>())  // else it is the held one
          keep(model_->place(s.sols[bi], kb, q), a, out);
      }
      if (opt_.hold) keep(model_->place(qa.template head<kRobotDof>(), kb, q), a, held);
    }
    out.insert(out.end(), held.begin(), held.end());
  }

  // Appends the hubs of layer g: the beam at the centre of the incidence limits, the scanner joints at the
  // centre of their ranges, Z_R evenly spread over its range, every IK solution.
  void hubs(std::size_t g, Scratch& s, std::vector<Candidate>& out, std::size_t& sampled) const {
    const std::size_t n = opt_.hub_rotations;
    if (n == 0) return;
    const auto& path = model_->path();
    const std::size_t k = path.layer[g];
    kinematics::Incidence inc;
    if (limits_.incidence.shape == geometry::IncidenceLimits::Shape::kTravelWork) {
      inc.travel = 0.5 * (limits_.incidence.travel_min + limits_.incidence.travel_max);
      inc.work = 0.5 * (limits_.incidence.work_min + limits_.incidence.work_max);
    }
    const Eigen::Vector3d u = 0.5 * (limits_.scanner_lower + limits_.scanner_upper);
    const double span = limits_.rotation_max - limits_.rotation_min;
    const bool full = span >= 2 * std::numbers::pi - 1e-12;  // a full turn: do not repeat its end
    Config q = Config::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const double f = full ? static_cast<double>(i) / static_cast<double>(n)
                            : (n == 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(n - 1));
      inc.rotation = limits_.rotation_min + f * span;
      s.sols.clear();
      model_->system().inverse(kinematics::beam_frame(path.kerf[k], inc), u, s.sols);
      for (const auto& r : s.sols) {
        if (!model_->place(r, k, q).ok) continue;
        out.push_back({q, kNone, 0});
        ++sampled;
      }
    }
  }

  // Appends the sampler's configurations at layer g (policy seeded with Rng::split(seed, g)).
  void sample_layer(std::size_t g, Scratch& s, std::vector<Candidate>& out, sampling::SamplingStats& st,
                    std::size_t& sampled) const {
    if (opt_.samples_per_layer == 0) return;
    Policy policy(Rng::split(seed_, g));
    const Pose& kerf = model_->path().kerf[model_->path().layer[g]];
    st = sampler_.sample(kerf, opt_.samples_per_layer, opt_.max_draws_per_layer, policy, s.ws,
                         [&](const Config& q, const sampling::RedundancySample&) { out.push_back({q, kNone, 0}); });
    sampled += st.valid;
  }

  // Merges candidates whose robot joints share a cell of `merge_fraction` of a layer step (keeping the first),
  // then caps their number (see below).
  void merge_and_cap(std::vector<Candidate>& cands, double dt, Scratch& s) const {
    if (opt_.merge_fraction > 0 && cands.size() > 1) {
      std::array<double, kRobotDof> inv{};
      for (std::size_t j = 0; j < inv.size(); ++j)
        inv[j] = 1.0 / (opt_.merge_fraction * model_->vmax(static_cast<int>(j)) * dt);
      auto& keys = s.keys;
      keys.resize(cands.size());
      for (std::size_t i = 0; i < cands.size(); ++i) {
        for (std::size_t j = 0; j < inv.size(); ++j)
          keys[i].first[j] = static_cast<std::int64_t>(std::floor(cands[i].q[static_cast<int>(j)] * inv[j]));
        keys[i].second = static_cast<std::uint32_t>(i);
      }
      std::sort(keys.begin(), keys.end());  // by cell, then by index: each cell's first candidate leads
      s.keep.assign(cands.size(), 0);
      for (std::size_t i = 0; i < keys.size(); ++i)
        if (i == 0 || keys[i].first != keys[i - 1].first) s.keep[keys[i].second] = 1;
      std::size_t w = 0;
      for (std::size_t i = 0; i < cands.size(); ++i)
        if (s.keep[i]) cands[w++] = cands[i];
      cands.resize(w);
    }
    const std::size_t cap = opt_.max_nodes_per_layer;
    if (cands.size() <= cap) return;
    // Half the cap for each kind (continuations, samples and hubs), what one kind leaves to the other; each
    // kind keeps its first candidates.
    std::size_t samples = 0;
    for (const auto& c : cands) samples += c.origin == kNone ? 1 : 0;
    const std::size_t continued = cands.size() - samples;
    std::size_t sample_room = std::max(cap / 2, cap - std::min(continued, cap));
    std::size_t room = cap - std::min(sample_room, samples);
    std::size_t w = 0;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      std::size_t& left = cands[i].origin == kNone ? sample_room : room;
      if (left == 0) continue;
      --left;
      cands[w++] = cands[i];
    }
    cands.resize(w);
  }

  // The bits of every candidate from the source layer: bits(b) = ∪ bits(a) over valid edges a → b, an edge
  // tested only when it would add bits (a candidate's own parent first, then the sources with most bits).
  // Fills s.bits (cands × words) and s.hints (cands × kHints). With `reasons`, every failed edge is counted
  // in `fails` by the first reason along it (MotionModel::edge); without, edges are only told valid or not
  // (MotionModel::edge_ok, cheaper) and `fails` is left alone: the bits, hints and counts are the same
  // either way, so a caller asks for the reasons only when it needs them (a layer that no edge reaches).
  void propagate(const Layer& src, std::size_t words, const std::vector<Candidate>& cands, std::size_t kb,
                 std::uint8_t side, Scratch& s, std::size_t& tested, std::size_t& valid, FailureCounts& fails,
                 bool reasons = false) const {
    sorted_sources(src, words, s);
    s.all.assign(words, 0);
    for (const std::uint32_t a : s.order) unite(s.all.data(), &src.bits[a * words], words);
    s.bits.assign(cands.size() * words, 0);
    s.hints.assign(cands.size() * kHints, kNone);
    // The robot joints' pre-check of every edge (the same comparisons as MotionModel::edge's first ones),
    // here, where it rejects most edges without a call.
    const std::array<double, kRobotDof> bound = model_->step_bounds(src.check, kb);
    for (std::size_t t = 0; t < cands.size(); ++t) {
      std::uint64_t* b = &s.bits[t * words];
      std::uint32_t* h = &s.hints[t * kHints];
      std::size_t nh = 0;
      const Config& qb = cands[t].q;
      auto try_edge = [&](std::uint32_t a) {
        ++tested;
        const Config& qa = src.nodes[a];
        if (reasons) {
          const Verdict v = model_->edge(qa, src.check, qb, kb);
          if (!v.ok) {
            fails.add(v);
            return;
          }
        } else {
          for (int j = 0; j < kRobotDof; ++j)
            if (!(std::abs(qb[j] - qa[j]) <= bound[static_cast<std::size_t>(j)])) return;
          if (!model_->edge_ok(qa, src.check, qb, kb, s.edge)) return;
        }
        ++valid;
        unite(b, &src.bits[a * words], words);
        if (nh < kHints) h[nh++] = a;
      };
      const std::uint32_t origin = cands[t].side == side ? cands[t].origin : kNone;
      if (origin != kNone && any(&src.bits[origin * words], words)) try_edge(origin);
      for (const std::uint32_t a : s.order) {
        if (equal(b, s.all.data(), words)) break;
        if (a == origin || subset(&src.bits[a * words], b, words)) continue;
        try_edge(a);
      }
    }
  }

  // One layer of a sweep: candidates from the previous layer, the hubs and the sampler, then their bits; the
  // candidates with some bit form the new layer.
  void step(Side& side, std::size_t g) {
    Scratch& s = side.dir > 0 ? scratch_[0] : scratch_[1];
    const Layer& src = side.layers.back();
    const std::size_t kb = model_->path().layer[g];
    FailureCounts node_fails, edge_fails;
    sampling::SamplingStats st = sampler_.empty_stats();
    s.cands.clear();
    continue_from(src, side.words, kb, 0, s, s.cands, node_fails, side.continued);
    hubs(g, s, s.cands, side.sampled);
    sample_layer(g, s, s.cands, st, side.sampled);
    merge_and_cap(s.cands, model_->dt(src.check, kb), s);
    propagate(src, side.words, s.cands, kb, 0, s, side.edges_tested, side.edges_valid, edge_fails);
    Layer l;
    l.layer = g;
    l.check = kb;
    for (std::size_t t = 0; t < s.cands.size(); ++t) {
      if (!any(&s.bits[t * side.words], side.words)) continue;
      l.nodes.push_back(s.cands[t].q);
      append(l.bits, s.bits, t, side.words);
      append(l.hints, s.hints, t, kHints);
    }
    l.nodes.shrink_to_fit();
    l.bits.shrink_to_fit();
    l.hints.shrink_to_fit();
    if (l.nodes.empty()) {
      side.died = g;
      if (!s.cands.empty()) {  // why every edge failed: the same tests again, with their reasons
        std::size_t tested = 0, valid = 0;
        propagate(src, side.words, s.cands, kb, 0, s, tested, valid, edge_fails, true);
      }
      side.reason = (side.dir > 0 ? "no entry reaches " : "no exit is reachable from ") + at_layer(g) + ": " +
                    (s.cands.empty() ? no_node_reason(st, node_fails, src.nodes.size())
                                     : no_edge_reason(side.dir > 0 ? g - 1 : g + 1, g, edge_fails));
    }
    side.layers.push_back(std::move(l));
  }

  template <class T>
  static void append(std::vector<T>& to, const std::vector<T>& from, std::size_t i, std::size_t n) {
    to.insert(to.end(), from.begin() + static_cast<std::ptrdiff_t>(i * n),
              from.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
  }

  std::string no_node_reason(const sampling::SamplingStats& st, const FailureCounts& node_fails,
                             std::size_t sources) const {
    std::ostringstream s;
    s << "no configuration there (sampler: " << st.draws << " draws, " << st.no_ik << " without IK solution";
    if (st.outside_limits != 0) s << ", " << st.outside_limits << " outside the limits";
    for (std::size_t i = 0; i < st.filter_count; ++i)
      if (st.rejected[i] != 0) s << ", " << st.rejected[i] << " rejected by '" << st.filter_names[i] << "'";
    s << "; continuation of " << sources << " nodes and " << opt_.hub_rotations
      << " hub rotations: " << describe(node_fails) << ")";
    return s.str();
  }
  std::string no_edge_reason(std::size_t from, std::size_t to, const FailureCounts& edge_fails) const {
    return "no valid edge between layer " + std::to_string(std::min(from, to)) + " and layer " +
           std::to_string(std::max(from, to)) + " (" + describe(edge_fails) + ")";
  }

  // The meeting layer m: candidates from both sides, the hubs and the sampler; entry bits from the entry
  // side, exit bits from the exit side. Every node with both, and every bridge, makes its pairs reachable.
  void meet(Side& fwd, Side& bwd, std::size_t m, Result& r) {
    Scratch& s = scratch_[0];
    Scratch& sb = scratch_[1];
    const Layer& fs = fwd.layers.back();
    const Layer& bs = bwd.layers.back();
    const std::size_t km = model_->path().layer[m];
    const std::size_t wf = fwd.words, wb = bwd.words;
    FailureCounts node_fails, fails_f, fails_b;
    sampling::SamplingStats st = sampler_.empty_stats();
    std::vector<Candidate> a, b;
    continue_from(fs, wf, km, 0, s, a, node_fails, fwd.continued);
    continue_from(bs, wb, km, 1, s, b, node_fails, bwd.continued);
    std::vector<Candidate>& cands = s.cands;
    cands.clear();
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {  // interleaved: both sides survive the cap
      if (i < a.size()) cands.push_back(a[i]);
      if (i < b.size()) cands.push_back(b[i]);
    }
    hubs(m, s, cands, fwd.sampled);
    sample_layer(m, s, cands, st, fwd.sampled);
    merge_and_cap(cands, model_->dt(fs.check, km), s);
    propagate(fs, wf, cands, km, 0, s, fwd.edges_tested, fwd.edges_valid, fails_f);
    propagate(bs, wb, cands, km, 1, sb, bwd.edges_tested, bwd.edges_valid, fails_b);
    // Keep the nodes with both.
    std::size_t with_f = 0, with_b = 0;
    Layer& mf = r.meet_f_;
    Layer& mb = r.meet_b_;
    mf.layer = mb.layer = m;
    mf.check = mb.check = km;
    for (std::size_t t = 0; t < cands.size(); ++t) {
      const bool hf = any(&s.bits[t * wf], wf), hb = any(&sb.bits[t * wb], wb);
      with_f += hf ? 1 : 0;
      with_b += hb ? 1 : 0;
      if (!hf || !hb) continue;
      mf.nodes.push_back(cands[t].q);
      append(mf.bits, s.bits, t, wf);
      append(mf.hints, s.hints, t, kHints);
      append(mb.bits, sb.bits, t, wb);
      append(mb.hints, sb.hints, t, kHints);
    }
    // rows[e]: the exits entry e reaches.
    const std::size_t ne = r.matrix_.entries(), nx = r.matrix_.exits();
    std::vector<std::uint64_t> rows(ne * wb, 0);
    for (std::size_t i = 0; i < mf.nodes.size(); ++i) {
      const std::uint64_t* f = &mf.bits[i * wf];
      for (std::size_t e = 0; e < ne; ++e)
        if (test(f, e)) unite(&rows[e * wb], &mb.bits[i * wb], wb);
    }
    std::size_t bridged = 0;
    if (opt_.bridges) bridged = bridge(fwd, bwd, rows, r);
    for (std::size_t e = 0; e < ne; ++e)
      for (std::size_t x = 0; x < nx; ++x)
        if (test(&rows[e * wb], x)) r.matrix_.set(e, x, 0.0);
    if (mf.nodes.empty() && bridged == 0) {
      if (cands.empty()) {
        fwd.died = m;
        fwd.reason = "no entry reaches " + at_layer(m) + ": " +
                     no_node_reason(st, node_fails, fs.nodes.size() + bs.nodes.size());
      } else if (with_f == 0) {
        fwd.died = m;
        std::size_t tested = 0, valid = 0;  // why every edge failed: the same tests again, with their reasons
        propagate(fs, wf, cands, km, 0, s, tested, valid, fails_f, true);
        fwd.reason = "no entry reaches " + at_layer(m) + ": " + no_edge_reason(m - 1, m, fails_f);
      } else if (with_b == 0) {
        bwd.died = m;
        std::size_t tested = 0, valid = 0;
        propagate(bs, wb, cands, km, 1, sb, tested, valid, fails_b, true);
        bwd.reason = "no exit is reachable from " + at_layer(m) + ": " + no_edge_reason(m, m + 1, fails_b);
      } else {
        meet_reason_ = "entries reach " + std::to_string(with_f) + " configurations of " + at_layer(m) +
                       " and exits are reachable from " + std::to_string(with_b) +
                       " others, but from none of the former, nor by a straight edge from layer " +
                       std::to_string(m - 1) + " to layer " + std::to_string(m + 1);
      }
    }
  }

  // Bridges: straight edges from the entry side's last layer (m − 1) across the meeting layer to the exit
  // side's last layer (m + 1), tested when they would add pairs to `rows`. Returns how many are valid.
  std::size_t bridge(Side& fwd, Side& bwd, std::vector<std::uint64_t>& rows, Result& r) {
    const Layer& fs = fwd.layers.back();
    const Layer& bs = bwd.layers.back();
    Scratch& s0 = scratch_[0];
    Scratch& s1 = scratch_[1];
    sorted_sources(fs, fwd.words, s0);
    sorted_sources(bs, bwd.words, s1);
    const double dt = model_->dt(fs.check, bs.check);
    const std::size_t wf = fwd.words, wb = bwd.words, ne = r.matrix_.entries();
    std::size_t found = 0;
    for (const std::uint32_t a : s0.order) {
      const std::uint64_t* fa = &fs.bits[a * wf];
      for (const std::uint32_t b : s1.order) {
        ++fwd.edges_tested;
        if (!model_->robot_step_ok(fs.nodes[a], bs.nodes[b], dt)) continue;
        const std::uint64_t* bb = &bs.bits[b * wb];
        bool adds = false;
        for (std::size_t e = 0; e < ne && !adds; ++e) adds = test(fa, e) && !subset(bb, &rows[e * wb], wb);
        if (!adds || !model_->edge_ok(fs.nodes[a], fs.check, bs.nodes[b], bs.check, s0.edge)) continue;
        ++fwd.edges_valid;
        ++found;
        for (std::size_t e = 0; e < ne; ++e)
          if (test(fa, e)) unite(&rows[e * wb], bb, wb);
        r.bridges_.emplace_back(a, b);
      }
    }
    return found;
  }

  const LadderOptions& opt_;
  const geometry::Contour& contour_;
  sampling::RedundancyLimits limits_;
  std::shared_ptr<const Model> model_;
  sampling::ConfigurationSampler<System, Filters> sampler_;
  std::uint64_t seed_;
  std::array<Scratch, 2> scratch_;
  std::string meet_reason_;
};

}  // namespace laserseq::connectivity::detail
