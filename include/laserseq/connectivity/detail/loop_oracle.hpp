#pragma once
// Private: the edge oracle of a closed contour made of open pieces (ContourConnectivity::loops) — the
// pieces' check points one after another, each question asked of the piece it falls in.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "laserseq/connectivity/detail/motion.hpp"
#include "laserseq/connectivity/detail/path.hpp"

namespace laserseq::connectivity::detail {

/// The pieces' oracles in processing order. Check point k of the loop is check point k − offset(j) of the
/// piece j it falls in; where two pieces meet, the later piece's first check point (the same point).
template <class System>
class LoopOracle final : public EdgeOracle<System> {
 public:
  using Config = typename System::Config;

  /// The loop of `pieces` (in processing order, each ending where the next begins).
  explicit LoopOracle(std::vector<std::shared_ptr<const EdgeOracle<System>>> pieces) : pieces_(std::move(pieces)) {
    double arc = 0;
    for (std::size_t j = 0; j < pieces_.size(); ++j) {
      const PathSamples& p = pieces_[j]->path();
      const bool last = j + 1 == pieces_.size();
      offset_.push_back(path_.arc.size());
      for (std::size_t i = 0; i < p.layers(); ++i)
        if (last || i + 1 < p.layers()) path_.layer.push_back(path_.arc.size() + p.layer[i]);
      const std::size_t n = last ? p.size() : p.size() - 1;
      for (std::size_t k = 0; k < n; ++k) {
        path_.arc.push_back(arc + p.arc[k]);
        path_.kerf.push_back(p.kerf[k]);
      }
      arc += p.length;
      path_.speed = p.speed;
    }
    path_.length = arc;
    if (!path_.arc.empty()) path_.arc.back() = arc;
  }

  /// Where piece j's check point 0 is along the loop.
  [[nodiscard]] std::size_t offset(std::size_t j) const { return offset_.at(j); }

  [[nodiscard]] const PathSamples& path() const noexcept override { return path_; }

  /// Only an edge within one piece (a loop's trajectories are made of the pieces' own).
  bool trace(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi, std::vector<std::size_t>& ks,
             std::vector<Config>& qs) const override {
    const std::size_t j = piece_of(klo);
    if (khi - offset_[j] >= pieces_[j]->path().size()) return false;
    const std::size_t before = ks.size();
    const bool ok = pieces_[j]->trace(lo, klo - offset_[j], hi, khi - offset_[j], ks, qs);
    for (std::size_t i = before; i < ks.size(); ++i) ks[i] += offset_[j];
    return ok;
  }
  Verdict place_robot(const Config& robot, std::size_t k, Config& q) const override {
    const std::size_t j = piece_of(k);
    return pieces_[j]->place_robot(robot, k - offset_[j], q);
  }
  bool margins(const Config& robot, std::size_t k, Margins& g) const override {
    const std::size_t j = piece_of(k);
    return pieces_[j]->margins(robot, k - offset_[j], g);
  }

 private:
  // The piece check point k falls in (the later one where two meet).
  [[nodiscard]] std::size_t piece_of(std::size_t k) const {
    const auto it = std::upper_bound(offset_.begin(), offset_.end(), k);
    return static_cast<std::size_t>(it - offset_.begin()) - 1;
  }

  std::vector<std::shared_ptr<const EdgeOracle<System>>> pieces_;
  std::vector<std::size_t> offset_;
  PathSamples path_;
};

}  // namespace laserseq::connectivity::detail
