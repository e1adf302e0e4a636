#pragma once
/// @file
/// Triangle meshes and STL files (binary and ASCII), the mesh format of robot links, fixtures and
/// workpieces. Compiled in `laserseq::collision` (src/collision/stl.cpp); this header does not include FCL.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/input_file.hpp"
#include "laserseq/core/types.hpp"

namespace laserseq::collision {

/// An indexed triangle mesh in metres. Plain data; share a loaded mesh read-only between threads (the
/// collision world keeps meshes in `std::shared_ptr<const TriangleMesh>`).
struct TriangleMesh {
  std::vector<Vec3> vertices;                          ///< vertex positions, m
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< vertex indices, counter-clockwise seen from outside

  /// The number of triangles.
  [[nodiscard]] std::size_t size() const noexcept { return triangles.size(); }
  /// True when there is no triangle.
  [[nodiscard]] bool empty() const noexcept { return triangles.empty(); }
  /// Corner `k` (0, 1, 2) of triangle `t`.
  [[nodiscard]] const Vec3& corner(std::size_t t, int k) const noexcept {
    return vertices[triangles[t][static_cast<std::size_t>(k)]];
  }
  /// The axis-aligned bounding box of the vertices (empty box for an empty mesh).
  [[nodiscard]] Eigen::AlignedBox3d bounds() const noexcept {
    Eigen::AlignedBox3d b;
    for (const Vec3& v : vertices) b.extend(v);
    return b;
  }
  /// The mesh with every vertex mapped by `t` (e.g. a unit scale or a placement).
  [[nodiscard]] TriangleMesh transformed(const Eigen::Affine3d& t) const {
    TriangleMesh m = *this;
    for (Vec3& v : m.vertices) v = t * v;
    return m;
  }
};

/// The closed 12-triangle surface of a box with full side lengths `size`, centred on the origin.
TriangleMesh box_mesh(const Vec3& size);

/// The encoding of an STL file.
enum class StlFormat {
  kBinary,  ///< 80-byte header, little-endian triangle count, 50 bytes per triangle
  kAscii,   ///< `solid … facet normal … outer loop … vertex x y z … endsolid`
};

/// Reads an STL file, binary or ASCII (detected from the size the binary header announces, then the
/// `solid` keyword). Coordinates are multiplied by `metres_per_unit` (1e-3 for a file in mm). Vertices that
/// are bitwise equal are merged; facets of zero area are dropped, with a message appended to `warnings`
/// (when not null) that says how many; the other triangles keep the file's order. Throws laserseq::Error
/// naming the file for a file that cannot be read, is not a regular file or is larger than `limits.stl`, is
/// not an STL file, is truncated (binary: fewer bytes than its triangle count needs; ASCII: a facet cut
/// off), has a NaN or infinite coordinate or one beyond ±100 m once scaled (naming the triangle), or has
/// no facet of non-zero area.
TriangleMesh read_stl(const std::filesystem::path& file, double metres_per_unit = 1.0,
                      std::vector<std::string>* warnings = nullptr, const ReadLimits& limits = {});

/// read_stl from the bytes of a file; `source` names it in messages.
TriangleMesh parse_stl(std::string_view bytes, std::string_view source = "<stl>", double metres_per_unit = 1.0,
                       std::vector<std::string>* warnings = nullptr);

/// The bytes of an STL file for `mesh` (coordinates in metres; binary stores floats). `name` goes into the
/// binary header or after `solid`.
std::string format_stl(const TriangleMesh& mesh, StlFormat format = StlFormat::kBinary,
                       std::string_view name = "laserseq");

/// Writes format_stl to `file`; throws laserseq::Error when it cannot be written.
void write_stl(const std::filesystem::path& file, const TriangleMesh& mesh, StlFormat format = StlFormat::kBinary,
               std::string_view name = "laserseq");

}  // namespace laserseq::collision
