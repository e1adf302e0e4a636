#pragma once
/// @file
/// The collision geometry of one object: a primitive or a shared triangle mesh, placed in its parent frame
/// (a robot link, the scanner head, the workpiece or the world). Plain data; no FCL type appears here.

#include <memory>
#include <string>
#include <variant>

#include "laserseq/collision/mesh.hpp"
#include "laserseq/core/types.hpp"

namespace laserseq::collision {

/// A box with full side lengths `size`, centred on its frame.
struct Box {
  Vec3 size = Vec3::Zero();  ///< sides along x, y, z, m
};
/// A sphere centred on its frame.
struct Sphere {
  double radius = 0;  ///< m
};
/// A solid cylinder along z, centred on its frame.
struct Cylinder {
  double radius = 0;  ///< m
  double length = 0;  ///< along z, m
};
/// A capsule: the points within `radius` of the segment of `length` along z, centred on its frame
/// (`length` 0 is a sphere).
struct Capsule {
  double radius = 0;  ///< m
  double length = 0;  ///< of the axis segment, m
};
/// A triangle mesh, shared (loaded once, used by every world and thread). Treated as a surface: an object
/// wholly inside a mesh without touching a triangle is not a contact.
struct Mesh {
  std::shared_ptr<const TriangleMesh> mesh;  ///< never null in a valid shape
};

/// One of the geometries.
using Geometry = std::variant<Box, Sphere, Cylinder, Capsule, Mesh>;

/// A named geometry placed in its parent frame.
struct Shape {
  std::string name;               ///< reported in contacts (e.g. "link_3", "P1", "table")
  Geometry geometry;              ///< what it is
  Pose pose = Pose::Identity();   ///< parent_T_shape
};

/// A shape from its parts.
inline Shape make_shape(std::string name, Geometry geometry, const Pose& pose = Pose::Identity()) {
  return Shape{std::move(name), std::move(geometry), pose};
}

}  // namespace laserseq::collision
