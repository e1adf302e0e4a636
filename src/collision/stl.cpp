// STL reading and writing. Binary files are recognised by their exact size (84 + 50·n bytes for the n
// triangles their header announces), ASCII ones by the `solid` keyword followed by text.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

#include "laserseq/collision/mesh.hpp"
#include "laserseq/core/detail/input_guard.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/input_file.hpp"

namespace laserseq::collision {

namespace {

static_assert(std::endian::native == std::endian::little, "STL reading assumes a little-endian machine");

constexpr std::size_t kHeader = 84;
constexpr std::size_t kRecord = 50;
// The largest coordinate magnitude of a mesh, m (the largest length of a cell file, docs/file-formats.md).
constexpr double kMaxMeshCoordinate = 100.0;

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw Error(std::string(source) + ": " + what);
}

// Merges bitwise-equal vertices while a mesh is read, and drops degenerate (zero-area) facets.
class MeshBuilder {
 public:
  MeshBuilder(std::string_view source, double scale) : source_(source), scale_(scale) {}
  // Facets read, and of them dropped as degenerate (with the first one's index).
  std::size_t facets = 0, degenerate = 0, first_degenerate = 0;
  void reserve(std::size_t triangles) {
    mesh_.triangles.reserve(triangles);
    index_.reserve(triangles);
  }
  void add(const std::array<std::array<double, 3>, 3>& v) {
    const std::size_t t = facets++;
    std::array<Vec3, 3> corners;
    for (int k = 0; k < 3; ++k) {
      const auto& p = v[static_cast<std::size_t>(k)];
      for (double c : p) {
        if (!std::isfinite(c)) {
          std::ostringstream s;
          s << "triangle " << t << " (0-based) has a coordinate that is not finite (" << c << ")";
          fail(source_, s.str());
        }
        if (!(std::abs(c * scale_) <= kMaxMeshCoordinate)) {
          std::ostringstream s;
          s << "triangle " << t << " (0-based) has a coordinate of " << c * scale_ << " m, beyond ±"
            << kMaxMeshCoordinate << " m (larger than any cell: is the mesh's unit right?)";
          fail(source_, s.str());
        }
      }
      corners[static_cast<std::size_t>(k)] = Vec3(p[0] * scale_, p[1] * scale_, p[2] * scale_);
    }
    // A facet of zero area has no inside or outside and contributes nothing to collision tests.
    if ((corners[1] - corners[0]).cross(corners[2] - corners[0]).squaredNorm() == 0.0) {
      if (degenerate++ == 0) first_degenerate = t;
      return;
    }
    std::array<std::uint32_t, 3> tri{};
    for (std::size_t k = 0; k < 3; ++k) tri[k] = vertex(corners[k]);
    mesh_.triangles.push_back(tri);
  }
  // The mesh; the facets dropped are reported to `warnings` (when not null); no facet left is an error.
  TriangleMesh take(std::vector<std::string>* warnings) {
    if (mesh_.empty()) {
      fail(source_, facets == 0 ? std::string("the STL file has no facet")
                                : "every one of its " + std::to_string(facets) + " facets has zero area");
    }
    if (degenerate > 0 && warnings != nullptr) {
      warnings->push_back(std::string(source_) + ": " + std::to_string(degenerate) + " of " +
                          std::to_string(facets) + " facets have zero area and were dropped (the first: triangle " +
                          std::to_string(first_degenerate) + ", 0-based)");
    }
    return std::move(mesh_);
  }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const noexcept {
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ULL;
      h ^= k.y + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
      h ^= k.z + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  std::uint32_t vertex(const Vec3& p) {
    // +0.0 and -0.0 are the same point.
    auto bits = [](double d) { return std::bit_cast<std::uint64_t>(d == 0.0 ? 0.0 : d); };
    const Key key{bits(p.x()), bits(p.y()), bits(p.z())};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }
  std::string_view source_;
  double scale_;
  TriangleMesh mesh_;
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

float read_float(const char* p) noexcept {
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

TriangleMesh parse_binary(std::string_view bytes, std::string_view source, double scale, std::uint32_t n,
                          std::vector<std::string>* warnings) {
  MeshBuilder b(source, scale);
  b.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + kHeader + kRecord * t + 12;  // skip the normal
    std::array<std::array<double, 3>, 3> v{};
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t c = 0; c < 3; ++c) v[k][c] = static_cast<double>(read_float(rec + 4 * (3 * k + c)));
    b.add(v);
  }
  return b.take(warnings);
}

// Whitespace-separated tokens with line numbers.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : s_(text) {}
  // The next token, empty at the end.
  std::string_view next() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  [[nodiscard]] int line() const noexcept { return line_; }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

TriangleMesh parse_ascii(std::string_view text, std::string_view source, double scale,
                         std::vector<std::string>* warnings) {
  Tokens tok(text);
  (void)tok.next();  // "solid"
  tok.skip_line();   // its optional name
  MeshBuilder b(source, scale);
  std::size_t facet = 0;
  auto where = [&] {
    std::ostringstream s;
    s << "line " << tok.line() << ", facet " << facet << " (0-based)";
    return s.str();
  };
  auto expect = [&](std::string_view word) {
    const std::string_view t = tok.next();
    if (t.empty()) fail(source, "truncated ASCII STL: the file ends inside a facet (" + where() + ")");
    if (t != word)
      fail(source, "malformed ASCII STL at " + where() + ": expected \"" + std::string(word) + "\", got \"" +
                       std::string(t) + "\"");
  };
  auto number = [&] {
    const std::string_view t = tok.next();
    if (t.empty()) fail(source, "truncated ASCII STL: the file ends inside a facet (" + where() + ")");
    double v = 0;
    const auto* first = t.data();
    const auto* last = t.data() + t.size();
    if (*first == '+') ++first;
    const auto r = std::from_chars(first, last, v);
    if (r.ec != std::errc() || r.ptr != last)
      fail(source, "malformed ASCII STL at " + where() + ": expected a number, got \"" + std::string(t) + "\"");
    return v;
  };
  for (;;) {
    const std::string_view t = tok.next();
    if (t.empty()) fail(source, "truncated ASCII STL: no \"endsolid\" after " + std::to_string(facet) + " facets");
    if (t == "endsolid") break;
    if (t != "facet")
      fail(source, "malformed ASCII STL at " + where() + ": expected \"facet\" or \"endsolid\", got \"" +
                       std::string(t) + "\"");
    expect("normal");
    for (int i = 0; i < 3; ++i) (void)number();
    expect("outer");
    expect("loop");
    std::array<std::array<double, 3>, 3> v{};
    for (auto& p : v) {
      expect("vertex");
      for (double& c : p) c = number();
    }
    expect("endloop");
    expect("endfacet");
    b.add(v);
    ++facet;
  }
  return b.take(warnings);
}

bool looks_like_text(std::string_view bytes) noexcept {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 512);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == 0 || (c < 32 && !std::isspace(c))) return false;
  }
  return true;
}

TriangleMesh parse_stl_bytes(std::string_view bytes, std::string_view source, double metres_per_unit,
                             std::vector<std::string>* warnings) {
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit)) {
    std::ostringstream s;
    s << "the unit scale must be positive (value " << metres_per_unit << ")";
    fail(source, s.str());
  }
  std::uint32_t n = 0;
  if (bytes.size() >= kHeader) {
    std::memcpy(&n, bytes.data() + 80, sizeof n);
    if (bytes.size() == kHeader + kRecord * static_cast<std::size_t>(n))
      return parse_binary(bytes, source, metres_per_unit, n, warnings);
  }
  std::size_t lead = 0;
  while (lead < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[lead]))) ++lead;
  if (bytes.substr(lead, 5) == "solid" && looks_like_text(bytes)) return parse_ascii(bytes, source, metres_per_unit, warnings);
  if (bytes.size() < kHeader)
    fail(source, "not an STL file: " + std::to_string(bytes.size()) +
                     " bytes, too short for a binary STL header, and no ASCII \"solid\"");
  const std::size_t expect = kHeader + kRecord * static_cast<std::size_t>(n);
  if (bytes.size() < expect)
    fail(source, "truncated binary STL: its header announces " + std::to_string(n) + " triangles (" +
                     std::to_string(expect) + " bytes), the file has " + std::to_string(bytes.size()) + " bytes");
  fail(source, "not an STL file: " + std::to_string(bytes.size()) + " bytes, but a binary STL of the " +
                   std::to_string(n) + " triangles its header would announce has " + std::to_string(expect) +
                   ", and it does not start with an ASCII \"solid\"");
}

}  // namespace

TriangleMesh box_mesh(const Vec3& size) {
  TriangleMesh m;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Two triangles per face, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TriangleMesh parse_stl(std::string_view bytes, std::string_view source, double metres_per_unit,
                       std::vector<std::string>* warnings) {
  return laserseq::detail::guard_input(source, [&] { return parse_stl_bytes(bytes, source, metres_per_unit, warnings); });
}

TriangleMesh read_stl(const std::filesystem::path& file, double metres_per_unit, std::vector<std::string>* warnings,
                      const ReadLimits& limits) {
  const std::string source = file.string();
  return laserseq::detail::guard_input(
      source, [&] { return parse_stl(read_input_file(file, limits.stl, "STL"), source, metres_per_unit, warnings); });
}

std::string format_stl(const TriangleMesh& mesh, StlFormat format, std::string_view name) {
  auto normal = [&](std::size_t t) {
    const Vec3 n = (mesh.corner(t, 1) - mesh.corner(t, 0)).cross(mesh.corner(t, 2) - mesh.corner(t, 0));
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
  };
  for (const auto& tri : mesh.triangles)
    for (const auto i : tri)
      if (i >= mesh.vertices.size())
        throw Error("format_stl: a triangle refers to vertex " + std::to_string(i) + " of " +
                    std::to_string(mesh.vertices.size()));
  if (format == StlFormat::kAscii) {
    std::ostringstream s;
    s.precision(17);
    s << "solid " << name << '\n';
    for (std::size_t t = 0; t < mesh.size(); ++t) {
      const Vec3 n = normal(t);
      s << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = mesh.corner(t, k);
        s << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
      }
      s << "    endloop\n  endfacet\n";
    }
    s << "endsolid " << name << '\n';
    return s.str();
  }
  if (mesh.size() > 0xFFFFFFFFu) throw Error("format_stl: too many triangles for a binary STL");
  std::string out(kHeader + kRecord * mesh.size(), '\0');
  // A binary header must not start with "solid", or readers may take it for ASCII.
  std::string header = "binary STL " + std::string(name);
  std::memcpy(out.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  const auto n = static_cast<std::uint32_t>(mesh.size());
  std::memcpy(out.data() + 80, &n, sizeof n);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    char* rec = out.data() + kHeader + kRecord * t;
    float f[12];
    const Vec3 nn = normal(t);
    for (int c = 0; c < 3; ++c) f[c] = static_cast<float>(nn[c]);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) f[3 + 3 * k + c] = static_cast<float>(mesh.corner(t, k)[c]);
    std::memcpy(rec, f, sizeof f);
  }
  return out;
}

void write_stl(const std::filesystem::path& file, const TriangleMesh& mesh, StlFormat format, std::string_view name) {
  const std::string bytes = format_stl(mesh, format, name);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw Error(file.string() + ": cannot open the STL file for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Error(file.string() + ": cannot write the STL file");
}

}  // namespace laserseq::collision
