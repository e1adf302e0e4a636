// GTSPLIB / TSPLIB instance reading and TSPLIB TOUR files.
//
// The reader works on the whole text at once with a small cursor that counts lines, so that every error
// can name the file and line where the problem is. Distances follow the TSPLIB95 specification exactly
// (the same integer functions LKH/GLKH use), because the published best-known values depend on them.
#include "laserseq/gtsp/tsplib.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "laserseq/core/detail/input_guard.hpp"
#include "laserseq/core/input_file.hpp"

namespace laserseq::gtsp {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
bool is_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
bool starts_numeric(std::string_view t) {
  if (t.empty()) return false;
  const char c = t.front();
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}
std::string upper(std::string_view s);

// True when `t` begins with a TSPLIB keyword: where a number was expected, the data ended early.
bool is_keyword_token(std::string_view t) {
  static constexpr std::array<std::string_view, 19> kKeywords = {"NAME",
                                                                 "TYPE",
                                                                 "COMMENT",
                                                                 "DIMENSION",
                                                                 "GTSP_SETS",
                                                                 "CAPACITY",
                                                                 "EOF",
                                                                 "EDGE_WEIGHT_TYPE",
                                                                 "EDGE_WEIGHT_FORMAT",
                                                                 "EDGE_DATA_FORMAT",
                                                                 "NODE_COORD_TYPE",
                                                                 "DISPLAY_DATA_TYPE",
                                                                 "NODE_COORD_SECTION",
                                                                 "DEPOT_SECTION",
                                                                 "DEMAND_SECTION",
                                                                 "EDGE_DATA_SECTION",
                                                                 "FIXED_EDGES_SECTION",
                                                                 "DISPLAY_DATA_SECTION",
                                                                 "EDGE_WEIGHT_SECTION"};
  std::size_t k = 0;
  while (k < t.size() && is_key_char(t[k])) ++k;
  const std::string key = upper(t.substr(0, k));
  return key == "GTSP_SET_SECTION" || key == "TOUR_SECTION" ||
         std::find(kKeywords.begin(), kKeywords.end(), key) != kKeywords.end();
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}
// The shortest text that reads back as v.
std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The whole stream, refused once it holds more than `max_bytes` bytes.
std::string read_all(std::istream& in, const std::string& source, std::uint64_t max_bytes, const char* kind) {
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw Error(source + ": more than " + std::to_string(max_bytes) + " bytes, the limit for " + kind +
                  " files (raise laserseq::ReadLimits to read it)");
  }
  if (in.bad()) throw Error(source + ": read error");
  return text;
}

// A cursor over the text that knows the current line, and formats errors as "source:line: message".
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  /// Skips white space (counting line breaks); false at the end of the text.
  bool skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    return pos_ < text_.size();
  }
  /// The next white-space separated token, without consuming it (empty at the end of the text).
  std::string_view peek() {
    if (!skip_space()) return {};
    std::size_t end = pos_;
    while (end < text_.size() && !is_space(text_[end])) ++end;
    return text_.substr(pos_, end - pos_);
  }
  /// Consumes and returns the next token (empty at the end of the text).
  std::string_view next() {
    const std::string_view t = peek();
    if (!t.empty()) last_line_ = line_;
    pos_ += t.size();
    return t;
  }
  /// Reads a keyword: the leading run of [A-Za-z0-9_] (so that "DIMENSION:" yields "DIMENSION").
  std::string keyword() {
    skip_space();
    const std::size_t start = pos_;
    const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
    if (pos_ >= text_.size() || !letter(text_[pos_])) return {};  // a keyword starts with a letter
    while (pos_ < text_.size() && is_key_char(text_[pos_])) ++pos_;
    last_line_ = line_;
    return upper(text_.substr(start, pos_ - start));
  }
  /// The rest of the current line after an optional ':' (the value of a specification keyword).
  std::string_view value() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && is_space(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == ':') ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    return trim(text_.substr(start, pos_ - start));
  }
  /// Skips an optional ':' after a section keyword, on the same line.
  void optional_colon() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && is_space(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == ':') ++pos_;
  }

  [[nodiscard]] int line() const noexcept { return line_; }
  /// Bytes of the text after the cursor.
  [[nodiscard]] std::size_t bytes_left() const noexcept { return text_.size() - pos_; }
  /// The line of the last token read (for errors found at the end of the text).
  [[nodiscard]] int last_line() const noexcept { return last_line_; }
  [[nodiscard]] bool at_end() { return !skip_space(); }

  /// An `Error` at the current line.
  /// At the end of the text that is the last line that held a token, not the line after the final newline.
  [[nodiscard]] Error error(const std::string& what) const {
    return error_at(pos_ >= text_.size() ? last_line_ : line_, what);
  }
  /// An `Error` at a given line.
  [[nodiscard]] Error error_at(int line, const std::string& what) const {
    return Error(source_ + ":" + std::to_string(line) + ": " + what);
  }

  /// "'tok'" or "end of file", for "found ..." parts of messages.
  static std::string found(std::string_view tok) {
    if (tok.empty()) return "end of file";
    constexpr std::size_t kMax = 40;
    return "'" + std::string(tok.substr(0, kMax)) + (tok.size() > kMax ? "...'" : "'");
  }

  /// Reads an integer token; `what` says what was expected.
  long long integer(const std::string& what) {
    skip_space();
    const int at = line_;
    const std::string_view t = next();
    long long v = 0;
    const char* end = t.data() + t.size();
    const char* first = t.data();
    if (!t.empty() && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, end, v);
    if (t.empty() || ec != std::errc() || ptr != end) throw error_at(at, "expected " + what + ", found " + found(t));
    return v;
  }
  /// Reads a finite real token; `what` says what was expected.
  double real(const std::string& what) {
    skip_space();
    const int at = line_;
    const std::string_view t = next();
    double v = 0.0;
    const char* end = t.data() + t.size();
    const char* first = t.data();
    if (!t.empty() && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, end, v);
    if (t.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
      throw error_at(at, "expected " + what + ", found " + found(t));
    }
    return v;
  }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;
};

enum class WeightType { Unset, Explicit, Euc2d, Ceil2d, Geo, Att };
enum class WeightFormat { Unset, Function, FullMatrix, UpperRow, LowerRow, UpperDiagRow, LowerDiagRow };

WeightType parse_weight_type(std::string_view v) {
  const std::string u = upper(v);
  if (u == "EXPLICIT") return WeightType::Explicit;
  if (u == "EUC_2D") return WeightType::Euc2d;
  if (u == "CEIL_2D") return WeightType::Ceil2d;
  if (u == "GEO") return WeightType::Geo;
  if (u == "ATT") return WeightType::Att;
  return WeightType::Unset;
}

// Column-wise formats of a symmetric matrix are the row-wise formats of its transpose, i.e. the same.
WeightFormat parse_weight_format(std::string_view v) {
  const std::string u = upper(v);
  if (u == "FUNCTION") return WeightFormat::Function;
  if (u == "FULL_MATRIX") return WeightFormat::FullMatrix;
  if (u == "UPPER_ROW" || u == "LOWER_COL") return WeightFormat::UpperRow;
  if (u == "LOWER_ROW" || u == "UPPER_COL") return WeightFormat::LowerRow;
  if (u == "UPPER_DIAG_ROW" || u == "LOWER_DIAG_COL") return WeightFormat::UpperDiagRow;
  if (u == "LOWER_DIAG_ROW" || u == "UPPER_DIAG_COL") return WeightFormat::LowerDiagRow;
  return WeightFormat::Unset;
}

// TSPLIB's nint: round half up (distances are non-negative).
double nint(double x) { return std::floor(x + 0.5); }

// TSPLIB95 GEO: latitude/longitude in DDD.MM (degrees truncated, minutes as the fraction), in radians.
double geo_radians(double x) {
  constexpr double kPi = 3.141592;
  const double deg = std::trunc(x);
  const double min = x - deg;
  return kPi * (deg + 5.0 * min / 3.0) / 180.0;
}

struct Coord {
  double x = 0.0;
  double y = 0.0;
};

double distance(WeightType type, const Coord& a, const Coord& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  switch (type) {
    case WeightType::Euc2d:
      return nint(std::sqrt(dx * dx + dy * dy));
    case WeightType::Ceil2d:
      return std::ceil(std::sqrt(dx * dx + dy * dy));
    case WeightType::Att: {
      // Pseudo-Euclidean: round, then round up if rounding went down.
      const double r = std::sqrt((dx * dx + dy * dy) / 10.0);
      const double t = nint(r);
      return t < r ? t + 1.0 : t;
    }
    case WeightType::Geo: {
      constexpr double kRrr = 6378.388;
      const double lat_a = geo_radians(a.x);
      const double lon_a = geo_radians(a.y);
      const double lat_b = geo_radians(b.x);
      const double lon_b = geo_radians(b.y);
      const double q1 = std::cos(lon_a - lon_b);
      const double q2 = std::cos(lat_a - lat_b);
      const double q3 = std::cos(lat_a + lat_b);
      // (int)(... + 1.0) of the specification: truncation of a positive value.
      return std::trunc(kRrr * std::acos(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3)) + 1.0);
    }
    case WeightType::Explicit:
    case WeightType::Unset:
      break;
  }
  return 0.0;
}

constexpr int kMaxDimension = 1'000'000;  // beyond this a dense matrix cannot be held anyway
// The largest weight or coordinate magnitude read: beyond 2^53 ≈ 9e15 doubles no longer hold every integer,
// and sums of a tour's weights must stay finite.
constexpr double kMaxWeight = 1e15;
constexpr double kMaxCoordinate = 1e12;

struct Header {
  std::string name;
  std::optional<int> dimension;
  std::optional<int> sets;
  int sets_line = 0;
  WeightType type = WeightType::Unset;
  int type_line = 0;
  WeightFormat format = WeightFormat::Unset;
  int format_line = 0;
};

int positive_int(Cursor& cur, std::string_view value, const std::string& key, int max) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || ptr != value.data() + value.size() || v <= 0 || v > max) {
    throw cur.error("expected a positive integer (at most " + std::to_string(max) + ") after " + key + ", found " +
                    Cursor::found(value));
  }
  return v;
}

void read_coords(Cursor& cur, int n, int section_line, std::vector<Coord>& coords) {
  coords.assign(static_cast<std::size_t>(n), Coord{});
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k) {
    const std::string_view t = cur.peek();
    if (!starts_numeric(t)) {
      throw cur.error("NODE_COORD_SECTION (line " + std::to_string(section_line) + ") has " + std::to_string(k) +
                      " of the DIMENSION " + std::to_string(n) + " nodes; expected a node id, found " +
                      Cursor::found(t));
    }
    const int at = cur.line();
    const long long id = cur.integer("a node id");
    if (id < 1 || id > n) {
      throw cur.error_at(at, "NODE_COORD_SECTION: node id " + std::to_string(id) + " is outside 1.." +
                                 std::to_string(n) + " (DIMENSION)");
    }
    const auto i = static_cast<std::size_t>(id - 1);
    if (seen[i]) throw cur.error_at(at, "NODE_COORD_SECTION: node " + std::to_string(id) + " is given twice");
    seen[i] = 1;
    coords[i].x = cur.real("the x coordinate of node " + std::to_string(id));
    coords[i].y = cur.real("the y coordinate of node " + std::to_string(id));
    if (!(std::abs(coords[i].x) <= kMaxCoordinate && std::abs(coords[i].y) <= kMaxCoordinate)) {
      throw cur.error_at(cur.last_line(), "NODE_COORD_SECTION: node " + std::to_string(id) +
                                   " has a coordinate beyond ±1e12 (its distances would not be exact)");
    }
  }
}

// The number of weights a section of `format` holds for n nodes.
std::uint64_t weight_count(int n, WeightFormat format) {
  const auto nn = static_cast<std::uint64_t>(n);
  switch (format) {
    case WeightFormat::FullMatrix:
      return nn * nn;
    case WeightFormat::UpperRow:
    case WeightFormat::LowerRow:
      return nn * (nn - 1) / 2;
    case WeightFormat::UpperDiagRow:
    case WeightFormat::LowerDiagRow:
      return nn * (nn + 1) / 2;
    case WeightFormat::Function:
    case WeightFormat::Unset:
      break;
  }
  return 0;
}

void read_weights(Cursor& cur, int n, WeightFormat format, int section_line, DenseCost& cost) {
  const std::uint64_t expected = weight_count(n, format);
  std::size_t count = 0;
  const bool mirror = format != WeightFormat::FullMatrix;  // triangular formats give both directions
  auto put = [&](int i, int j) {
    const std::string_view t = cur.peek();
    if (t.empty() || is_keyword_token(t)) {
      throw cur.error("EDGE_WEIGHT_SECTION (line " + std::to_string(section_line) + ") is truncated: expected " +
                      std::to_string(expected) + " weights for DIMENSION " + std::to_string(n) + ", found " +
                      std::to_string(count) + " before " + Cursor::found(t));
    }
    const double w = cur.real("a number (weight of " + std::to_string(i + 1) + " -> " + std::to_string(j + 1) +
                              ") in EDGE_WEIGHT_SECTION");
    if (!(w >= 0 && w <= kMaxWeight) && i != j) {  // (the diagonal is never used: files put anything there)
      throw cur.error_at(cur.last_line(), "EDGE_WEIGHT_SECTION: the weight of " + std::to_string(i + 1) + " -> " +
                                              std::to_string(j + 1) + " is " + number_text(w) +
                                              "; expected a weight in [0, 1e15]");
    }
    cost.at(i, j) = w;
    if (mirror) cost.at(j, i) = w;
    ++count;
  };
  switch (format) {
    case WeightFormat::FullMatrix:
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) put(i, j);
      break;
    case WeightFormat::UpperRow:
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) put(i, j);
      break;
    case WeightFormat::LowerRow:
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < i; ++j) put(i, j);
      break;
    case WeightFormat::UpperDiagRow:
      for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) put(i, j);
      break;
    case WeightFormat::LowerDiagRow:
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) put(i, j);
      break;
    case WeightFormat::Function:
    case WeightFormat::Unset:
      break;
  }
}

// Reads `set node ... -1` groups while the next token is a number. Returns the member lists by set id.
std::vector<std::vector<int>> read_sets(Cursor& cur, const Header& h, int section_line) {
  const int n = *h.dimension;
  std::vector<std::vector<int>> by_id;
  std::vector<int> id_line;                                // line where each set id was given (0 = not given)
  std::vector<int> owner(static_cast<std::size_t>(n), 0);  // 1-based set id of each node, 0 = none
  int groups = 0;
  if (h.sets && *h.sets > n) {
    throw cur.error_at(h.sets_line, "GTSP_SETS : " + std::to_string(*h.sets) + " exceeds DIMENSION " +
                                        std::to_string(n) + " (every set holds at least one node)");
  }
  while (starts_numeric(cur.peek())) {
    const int at = cur.line();
    const long long id = cur.integer("a set id");
    const long long max_id = h.sets ? *h.sets : static_cast<long long>(n);
    if (id < 1 || id > max_id) {
      throw cur.error_at(at, "GTSP_SET_SECTION: set id " + std::to_string(id) + " is outside 1.." +
                                 std::to_string(max_id) + (h.sets ? " (GTSP_SETS)" : " (DIMENSION)"));
    }
    const auto s = static_cast<std::size_t>(id - 1);
    if (by_id.size() <= s) {
      by_id.resize(s + 1);
      id_line.resize(s + 1, 0);
    }
    if (id_line[s] != 0) {
      throw cur.error_at(at, "GTSP_SET_SECTION: set " + std::to_string(id) + " is given twice (first on line " +
                                 std::to_string(id_line[s]) + ")");
    }
    id_line[s] = at;
    ++groups;
    for (;;) {
      const std::string_view t = cur.peek();
      if (!starts_numeric(t)) {
        throw cur.error("GTSP_SET_SECTION: set " + std::to_string(id) + ": expected a node id or -1, found " +
                        Cursor::found(t));
      }
      const long long v = cur.integer("a node id");
      if (v == -1) break;
      const int vl = cur.line();
      if (v < 1 || v > n) {
        throw cur.error_at(vl, "GTSP_SET_SECTION: set " + std::to_string(id) + " names node " + std::to_string(v) +
                                   ", outside 1.." + std::to_string(n) + " (DIMENSION)");
      }
      int& o = owner[static_cast<std::size_t>(v - 1)];
      if (o != 0) {
        throw cur.error_at(vl, "GTSP_SET_SECTION: node " + std::to_string(v) + " is in set " + std::to_string(o) +
                                   " and in set " + std::to_string(id) + "; expected each node in exactly one set");
      }
      o = static_cast<int>(id);
      by_id[s].push_back(static_cast<int>(v - 1));
    }
    if (by_id[s].empty()) throw cur.error_at(at, "GTSP_SET_SECTION: set " + std::to_string(id) + " is empty");
  }
  const int given = groups;
  if (h.sets && given != *h.sets) {
    throw cur.error_at(section_line, "GTSP_SETS : " + std::to_string(*h.sets) + " (line " +
                                         std::to_string(h.sets_line) + ") but GTSP_SET_SECTION gives " +
                                         std::to_string(given) + " sets");
  }
  for (std::size_t s = 0; s < by_id.size(); ++s) {
    if (id_line[s] == 0) {
      throw cur.error_at(section_line, "GTSP_SET_SECTION: set " + std::to_string(s + 1) + " is missing (" +
                                           std::to_string(given) + " sets given, ids must be 1.." +
                                           std::to_string(given) + ")");
    }
  }
  for (int v = 0; v < n; ++v) {
    if (owner[static_cast<std::size_t>(v)] == 0) {
      throw cur.error_at(section_line, "GTSP_SET_SECTION: node " + std::to_string(v + 1) +
                                           " is in no set; expected each of the DIMENSION " + std::to_string(n) +
                                           " nodes in exactly one set");
    }
  }
  return by_id;
}

// DIMENSION n, checked against the text and memory before anything of size n or n² is allocated: every
// node is named in GTSP_SET_SECTION (at least 2 bytes each: a digit and a separator), and the dense cost
// matrix has n² doubles.
void check_dimension(const Cursor& cur, int line, int n, std::size_t text_bytes, const ReadLimits& limits) {
  const auto nn = static_cast<std::uint64_t>(n);
  if (2 * nn > text_bytes + 1) {
    throw cur.error_at(line, "DIMENSION " + std::to_string(n) + " cannot be right: a GTSP_SET_SECTION of " +
                                 std::to_string(n) + " nodes needs at least " + std::to_string(2 * nn - 1) +
                                 " bytes, the whole file has " + std::to_string(text_bytes));
  }
  if (nn * nn * sizeof(double) > limits.dense_matrix) {
    throw cur.error_at(line, "DIMENSION " + std::to_string(n) + ": its dense cost matrix would take " +
                                 std::to_string(nn * nn * sizeof(double)) + " bytes, more than the limit of " +
                                 std::to_string(limits.dense_matrix) + " (laserseq::ReadLimits::dense_matrix)");
  }
}

// A weight section of `expected` numbers needs at least 2·expected − 1 bytes of the text after it.
void check_weight_count(const Cursor& cur, int line, int n, std::uint64_t expected, std::size_t bytes_left) {
  if (expected > 0 && 2 * expected - 1 > bytes_left) {
    throw cur.error_at(line, "EDGE_WEIGHT_SECTION: DIMENSION " + std::to_string(n) + " needs " +
                                 std::to_string(expected) + " weights (at least " + std::to_string(2 * expected - 1) +
                                 " bytes), only " + std::to_string(bytes_left) + " bytes follow");
  }
}

DenseInstance parse_gtsplib(std::string_view text, const std::string& source, const ReadLimits& limits) {
  Cursor cur(text, source);
  Header h;
  std::vector<Coord> coords;
  bool have_coords = false;
  DenseCost cost;
  bool have_weights = false;
  std::vector<std::vector<int>> sets;
  bool have_sets = false;

  auto need_dimension = [&](const std::string& section) {
    if (!h.dimension) throw cur.error("expected DIMENSION before " + section + ", found none");
    return *h.dimension;
  };

  while (!cur.at_end()) {
    const int line = cur.line();
    const std::string_view tok = cur.peek();
    const std::string key = cur.keyword();
    if (key.empty()) throw cur.error_at(line, "expected a keyword, found " + Cursor::found(tok));
    if (key == "EOF") break;
    if (key == "NAME") {
      h.name = std::string(cur.value());
    } else if (key == "COMMENT" || key == "NODE_COORD_TYPE" || key == "DISPLAY_DATA_TYPE" || key == "CAPACITY") {
      cur.value();  // informational
    } else if (key == "TYPE") {
      // Free text is common ("GTSP (M.~Hofmeister)", "TSP" on a GTSP file); symmetry comes from the matrix.
      const std::string v = upper(cur.value());
      const std::string_view first = std::string_view(v).substr(0, v.find_first_of(" \t("));
      if (first != "GTSP" && first != "AGTSP" && first != "TSP" && first != "ATSP") {
        throw cur.error_at(line, "expected TYPE GTSP, AGTSP, TSP or ATSP, found " + Cursor::found(v));
      }
    } else if (key == "DIMENSION") {
      h.dimension = positive_int(cur, cur.value(), "DIMENSION", kMaxDimension);
      check_dimension(cur, line, *h.dimension, text.size(), limits);
    } else if (key == "GTSP_SETS") {
      h.sets = positive_int(cur, cur.value(), "GTSP_SETS", kMaxDimension);
      h.sets_line = line;
    } else if (key == "EDGE_WEIGHT_TYPE") {
      const std::string_view v = cur.value();
      h.type = parse_weight_type(v);
      h.type_line = line;
      if (h.type == WeightType::Unset) {
        throw cur.error_at(
            line, "expected EDGE_WEIGHT_TYPE EXPLICIT, EUC_2D, CEIL_2D, GEO or ATT, found " + Cursor::found(v));
      }
    } else if (key == "EDGE_WEIGHT_FORMAT") {
      const std::string_view v = cur.value();
      h.format = parse_weight_format(v);
      h.format_line = line;
      if (h.format == WeightFormat::Unset) {
        throw cur.error_at(line,
                           "expected EDGE_WEIGHT_FORMAT FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW, "
                           "LOWER_DIAG_ROW or FUNCTION, found " +
                               Cursor::found(v));
      }
    } else if (key == "NODE_COORD_SECTION") {
      cur.optional_colon();
      const int n = need_dimension(key);
      if (have_coords) throw cur.error_at(line, "NODE_COORD_SECTION is given twice");
      read_coords(cur, n, line, coords);
      have_coords = true;
    } else if (key == "DISPLAY_DATA_SECTION") {
      cur.optional_colon();
      std::vector<Coord> ignored;  // drawing coordinates only; never distances
      read_coords(cur, need_dimension(key), line, ignored);
    } else if (key == "EDGE_WEIGHT_SECTION") {
      cur.optional_colon();
      const int n = need_dimension(key);
      if (have_weights) throw cur.error_at(line, "EDGE_WEIGHT_SECTION is given twice");
      if (h.format == WeightFormat::Unset || h.format == WeightFormat::Function) {
        throw cur.error_at(line,
                           "expected EDGE_WEIGHT_FORMAT (FULL_MATRIX, UPPER_ROW, ...) before "
                           "EDGE_WEIGHT_SECTION, found " +
                               std::string(h.format == WeightFormat::Unset ? "none" : "FUNCTION"));
      }
      check_weight_count(cur, line, n, weight_count(n, h.format), cur.bytes_left());
      cost = DenseCost(n);
      read_weights(cur, n, h.format, line, cost);
      have_weights = true;
    } else if (key == "GTSP_SET_SECTION") {
      cur.optional_colon();
      need_dimension(key);
      if (have_sets) throw cur.error_at(line, "GTSP_SET_SECTION is given twice");
      sets = read_sets(cur, h, line);
      have_sets = true;
    } else {
      throw cur.error_at(line, "expected a TSPLIB keyword, found " + Cursor::found(tok));
    }
  }

  const int end_line = cur.last_line();
  if (!h.dimension) throw cur.error_at(end_line, "expected DIMENSION, found none");
  const int n = *h.dimension;
  if (h.type == WeightType::Unset) throw cur.error_at(end_line, "expected EDGE_WEIGHT_TYPE, found none");
  if (h.type == WeightType::Explicit) {
    if (!have_weights) {
      throw cur.error_at(end_line, "expected EDGE_WEIGHT_SECTION (EDGE_WEIGHT_TYPE EXPLICIT, line " +
                                       std::to_string(h.type_line) + "), found none");
    }
  } else {
    if (!have_coords) {
      throw cur.error_at(end_line, "expected NODE_COORD_SECTION (EDGE_WEIGHT_TYPE on line " +
                                       std::to_string(h.type_line) + "), found none");
    }
    // A FUNCTION (or any) EDGE_WEIGHT_FORMAT is meaningless for coordinate types: ignore it, and any
    // explicit weights too, since the type decides how distances are computed.
    cost = DenseCost(n);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double d = distance(h.type, coords[static_cast<std::size_t>(i)], coords[static_cast<std::size_t>(j)]);
        cost.at(i, j) = d;
        cost.at(j, i) = d;
      }
    }
  }
  if (!have_sets) throw cur.error_at(end_line, "expected GTSP_SET_SECTION, found none");
  for (int i = 0; i < n; ++i) cost.at(i, i) = 0.0;  // files often put 9999 or 0 there; never used

  const Symmetry sym = cost.is_symmetric() ? Symmetry::Symmetric : Symmetry::Asymmetric;
  std::string name = h.name;
  if (name.empty()) name = std::filesystem::path(source).stem().string();
  // The lists were validated above, so this constructor does not throw.
  Clustering clustering(n, sets);
  return {std::move(clustering), std::move(cost), sym, std::move(name)};
}

std::vector<int> parse_tour(std::string_view text, const std::string& source, std::string* name) {
  Cursor cur(text, source);
  std::optional<int> dimension;
  int dimension_line = 0;
  std::vector<int> tour;
  bool have_section = false;
  while (!cur.at_end()) {
    const int line = cur.line();
    const std::string_view tok = cur.peek();
    const std::string key = cur.keyword();
    if (key.empty()) throw cur.error_at(line, "expected a keyword, found " + Cursor::found(tok));
    if (key == "EOF") break;
    if (key == "NAME" || key == "COMMENT") {
      const std::string v(cur.value());
      if (key == "NAME" && name != nullptr) *name = v;
    } else if (key == "TYPE") {
      const std::string v = upper(cur.value());
      if (v != "TOUR") throw cur.error_at(line, "expected TYPE : TOUR, found " + Cursor::found(v));
    } else if (key == "DIMENSION") {
      dimension = positive_int(cur, cur.value(), "DIMENSION", kMaxDimension);
      dimension_line = line;
    } else if (key == "TOUR_SECTION") {
      cur.optional_colon();
      if (have_section) throw cur.error_at(line, "TOUR_SECTION is given twice");
      have_section = true;
      // Ids up to -1; GLKH always writes the -1, but a missing one at the end of the file is harmless.
      while (starts_numeric(cur.peek())) {
        const int at = cur.line();
        const long long v = cur.integer("a node id in TOUR_SECTION");
        if (v == -1) break;
        if (v < 1 || v > std::numeric_limits<int>::max()) {
          throw cur.error_at(at, "TOUR_SECTION: expected a node id >= 1 or -1, found " + std::to_string(v));
        }
        tour.push_back(static_cast<int>(v - 1));
      }
    } else {
      throw cur.error_at(line, "expected a TOUR keyword (NAME, COMMENT, TYPE, DIMENSION, TOUR_SECTION, EOF), found " +
                                   Cursor::found(tok));
    }
  }
  if (!have_section) throw cur.error_at(cur.last_line(), "expected TOUR_SECTION, found none");
  if (dimension && static_cast<std::size_t>(*dimension) != tour.size()) {
    throw cur.error_at(dimension_line, "DIMENSION : " + std::to_string(*dimension) + " but TOUR_SECTION lists " +
                                           std::to_string(tour.size()) + " nodes");
  }
  return tour;
}

}  // namespace

DenseInstance read_gtsplib(std::istream& in, const std::string& source, const ReadLimits& limits) {
  return laserseq::detail::guard_input(
      source, [&] { return parse_gtsplib(read_all(in, source, limits.gtsplib, "GTSPLIB"), source, limits); });
}

DenseInstance read_gtsplib(const std::filesystem::path& path, const ReadLimits& limits) {
  const std::string source = path.string();
  return laserseq::detail::guard_input(
      source, [&] { return parse_gtsplib(read_input_file(path, limits.gtsplib, "GTSPLIB"), source, limits); });
}

std::vector<int> read_tour(std::istream& in, const std::string& source, const ReadLimits& limits,
                           std::string* name) {
  return laserseq::detail::guard_input(source,
                                       [&] { return parse_tour(read_all(in, source, limits.tour, "TOUR"), source, name); });
}

std::vector<int> read_tour(const std::filesystem::path& path, const ReadLimits& limits, std::string* name) {
  const std::string source = path.string();
  return laserseq::detail::guard_input(
      source, [&] { return parse_tour(read_input_file(path, limits.tour, "TOUR"), source, name); });
}

void write_tour(std::ostream& out, std::span<const int> tour, const std::string& name, double cost) {
  std::string text;
  text.reserve(64 + tour.size() * 8);
  text += "NAME : " + (name.empty() ? std::string("tour") : name) + "\n";
  if (std::isfinite(cost)) {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), cost);  // shortest exact form
    text += "COMMENT : Length = ";
    text.append(buf.data(), r.ptr);
    text += "\n";
  }
  text += "TYPE : TOUR\nDIMENSION : " + std::to_string(tour.size()) + "\nTOUR_SECTION\n";
  for (std::size_t k = 0; k < tour.size(); ++k) {
    if (tour[k] < 0) throw Error("write_tour: tour position " + std::to_string(k + 1) + " holds a negative node id");
    text += std::to_string(tour[k] + 1);
    text += '\n';
  }
  text += "-1\nEOF\n";
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_tour(const std::filesystem::path& path, std::span<const int> tour, const std::string& name, double cost) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path.string() + ": cannot open the TOUR file for writing");
  write_tour(out, tour, name, cost);
  out.close();
  if (!out) throw Error(path.string() + ": error while writing the TOUR file");
}

}  // namespace laserseq::gtsp
