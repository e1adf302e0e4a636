#pragma once
/// @file
/// `SolutionSet`: the fixed-capacity, allocation-free container that inverse kinematics appends into.

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace laserseq::kinematics {

/// Up to `Capacity` joint vectors of size N, stored inline (no heap allocation, ever).
///
/// Inverse-kinematics functions *append* to it and never clear it, so one set can collect the solutions
/// of several calls. When it is full, further `push_back`s are dropped and `overflowed()` turns true, so a
/// caller can tell a complete answer from a truncated one without any check in the solver's hot loop.
/// Not thread-safe; give each thread its own (it is cheap: nothing is initialised on construction).
///
/// Example:
/// @code
/// laserseq::kinematics::OpwModel robot = laserseq::kinematics::kuka_kr120r2500pro();
/// laserseq::kinematics::OpwModel::Solutions sols;    // SolutionSet<6, 64>
/// robot.inverse(pose, sols);
/// for (const auto& q : sols) use(q);
/// @endcode
template <int N, std::size_t Capacity>
class SolutionSet {
 public:
  /// One joint vector.
  using value_type = Eigen::Matrix<double, N, 1>;
  using iterator = value_type*;              ///< iterator over the stored solutions
  using const_iterator = const value_type*;  ///< const iterator over the stored solutions

  /// The most solutions the set can hold.
  static constexpr std::size_t capacity() noexcept { return Capacity; }
  /// The number of stored solutions.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// True when no solution is stored.
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// True when no more solution fits.
  [[nodiscard]] bool full() const noexcept { return size_ == Capacity; }
  /// True when a `push_back` was dropped because the set was full (reset by `clear`).
  [[nodiscard]] bool overflowed() const noexcept { return overflowed_; }

  /// Appends q; returns false (and records the overflow) when the set is full.
  bool push_back(const value_type& q) noexcept {
    if (size_ == Capacity) {
      overflowed_ = true;
      return false;
    }
    data_[size_++] = q;
    return true;
  }
  /// Appends an uninitialised solution and returns it for the caller to fill (cheaper than building a vector
  /// and copying it); returns nullptr and records the overflow when the set is full.
  value_type* append_slot() noexcept {
    if (size_ == Capacity) {
      overflowed_ = true;
      return nullptr;
    }
    return &data_[size_++];
  }
  /// Removes every solution and the overflow flag.
  void clear() noexcept {
    size_ = 0;
    overflowed_ = false;
  }
  /// Keeps the first n solutions (n <= size()).
  void truncate(std::size_t n) noexcept {
    if (n < size_) size_ = n;
  }

  /// The i-th solution, i < size().
  value_type& operator[](std::size_t i) noexcept { return data_[i]; }
  /// The i-th solution, i < size().
  const value_type& operator[](std::size_t i) const noexcept { return data_[i]; }
  /// First solution.
  iterator begin() noexcept { return data_.data(); }
  /// Past the last solution.
  iterator end() noexcept { return data_.data() + size_; }
  /// First solution.
  const_iterator begin() const noexcept { return data_.data(); }
  /// Past the last solution.
  const_iterator end() const noexcept { return data_.data() + size_; }

 private:
  std::array<value_type, Capacity> data_;
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

}  // namespace laserseq::kinematics
