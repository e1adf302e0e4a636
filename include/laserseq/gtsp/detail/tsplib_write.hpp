#pragma once
/// @file
/// Template definitions of the GTSPLIB writer (included at the end of tsplib.hpp; do not include directly).

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/gtsp/instance.hpp"

namespace laserseq::gtsp {
namespace detail {

/// "1.5" for a double in its shortest exact form (for messages that must show the offending value).
inline std::string format_double(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

/// Throws unless c is a finite, non-negative cost; i and j are 0-based and named 1-based.
inline void check_writable_cost(double c, int i, int j) {
  if (!std::isfinite(c) || c < 0.0) {
    throw Error("write_gtsplib: cost(" + std::to_string(i + 1) + ", " + std::to_string(j + 1) +
                ") = " + format_double(c) + "; GTSPLIB weights must be finite and non-negative");
  }
}

/// llround(c * scale) after checking, on the double, that it fits in [0, max_weight]: llround of a value
/// beyond the range of long long is undefined, so the comparison must come first.
inline long long scaled_weight(double c, double scale, std::int64_t max_weight, int i, int j) {
  check_writable_cost(c, i, j);
  const double x = c * scale;
  // llround(x) <= max_weight exactly when x < max_weight + 0.5 (halves round away from zero).
  if (!(x < static_cast<double>(max_weight) + 0.5)) {
    throw Error("write_gtsplib: cost(" + std::to_string(i + 1) + ", " + std::to_string(j + 1) +
                ") = " + format_double(c) + " times scale " + format_double(scale) + " is " + format_double(x) +
                ", above max_weight " + std::to_string(max_weight) +
                "; lower the scale (see gtsplib_scale_to_fit) or raise max_weight");
  }
  return std::llround(x);
}

inline void check_options(double scale, std::int64_t max_weight) {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw Error("write_gtsplib: scale must be finite and positive, got " + format_double(scale));
  }
  if (max_weight < 0) throw Error("write_gtsplib: max_weight must be non-negative, got " + std::to_string(max_weight));
}

/// One line of free text: a line break inside NAME or COMMENT would end the field and corrupt the file.
inline std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// Appends text to a char buffer and hands it to the stream in large blocks (writing 10^8 weights
/// through ostream<< one by one would take minutes).
class BlockWriter {
 public:
  explicit BlockWriter(std::ostream& out) : out_(out), buf_(kSize) {}
  void put(std::string_view s) {
    if (s.size() > kSize - used_) flush();
    if (s.size() > kSize) {
      out_.write(s.data(), static_cast<std::streamsize>(s.size()));
      return;
    }
    s.copy(buf_.data() + used_, s.size());
    used_ += s.size();
  }
  void put(char c) {
    if (used_ == kSize) flush();
    buf_[used_++] = c;
  }
  void put(long long v) {
    if (kSize - used_ < kMaxDigits) flush();
    const auto r = std::to_chars(buf_.data() + used_, buf_.data() + kSize, v);
    used_ = static_cast<std::size_t>(r.ptr - buf_.data());
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(used_));
    used_ = 0;
  }

 private:
  static constexpr std::size_t kSize = std::size_t{1} << 20;
  static constexpr std::size_t kMaxDigits = 24;
  std::ostream& out_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
};

}  // namespace detail

template <CostFunction Cost>
double gtsplib_scale_to_fit(const Instance<Cost>& inst, std::int64_t max_weight) {
  detail::check_options(1.0, max_weight);
  const int n = inst.node_count();
  double max_cost = 0.0;
  int max_i = 0;
  int max_j = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const double c = inst.cost(i, j);
      detail::check_writable_cost(c, i, j);
      if (c > max_cost) {
        max_cost = c;
        max_i = i;
        max_j = j;
      }
    }
  }
  // Rounding is monotone, so the largest cost decides; try 10^6, 10^5, ..., 1.
  for (int e = 6; e >= 0; --e) {
    const double scale = std::pow(10.0, e);
    if (max_cost * scale < static_cast<double>(max_weight) + 0.5) return scale;
  }
  throw Error("gtsplib_scale_to_fit: cost(" + std::to_string(max_i + 1) + ", " + std::to_string(max_j + 1) +
              ") = " + detail::format_double(max_cost) + " exceeds max_weight " + std::to_string(max_weight) +
              " even at scale 1");
}

template <CostFunction Cost>
void write_gtsplib(std::ostream& out, const Instance<Cost>& inst, const GtsplibWriteOptions& opt) {
  detail::check_options(opt.scale, opt.max_weight);
  const int n = inst.node_count();
  const int m = inst.cluster_count();
  if (n <= 0 || m <= 0) throw Error("write_gtsplib: the instance has no nodes or no clusters");

  detail::BlockWriter w(out);
  w.put("NAME : ");
  w.put(inst.name().empty() ? std::string("unnamed") : detail::one_line(inst.name()));
  w.put(inst.symmetric() ? "\nTYPE : GTSP\n" : "\nTYPE : AGTSP\n");
  if (!opt.comment.empty()) {
    w.put("COMMENT : ");
    w.put(detail::one_line(opt.comment));
    w.put('\n');
  }
  w.put("DIMENSION : ");
  w.put(static_cast<long long>(n));
  w.put("\nGTSP_SETS : ");
  w.put(static_cast<long long>(m));
  w.put("\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n");
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j > 0) w.put(' ');
      // The diagonal is never asked of the cost function (its contract), and GLKH ignores it.
      w.put(i == j ? 0LL : detail::scaled_weight(inst.cost(i, j), opt.scale, opt.max_weight, i, j));
    }
    w.put('\n');
  }
  w.put("GTSP_SET_SECTION\n");
  const Clustering& cl = inst.clustering();
  for (int c = 0; c < m; ++c) {
    w.put(static_cast<long long>(c + 1));
    for (const int v : cl.members(c)) {
      w.put(' ');
      w.put(static_cast<long long>(v + 1));
    }
    w.put(" -1\n");
  }
  w.put("EOF\n");
  w.flush();
}

template <CostFunction Cost>
void write_gtsplib(const std::filesystem::path& path, const Instance<Cost>& inst, const GtsplibWriteOptions& opt) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path.string() + ": cannot open the GTSPLIB file for writing");
  try {
    write_gtsplib(out, inst, opt);
    out.close();
    if (!out) throw Error(path.string() + ": error while writing the GTSPLIB file");
  } catch (...) {
    // Do not leave a truncated file that a later run could mistake for a complete one.
    out.close();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw;
  }
}

}  // namespace laserseq::gtsp
