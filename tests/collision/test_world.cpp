// Collision answers of the world against cases with known answers: a box beside a link, a link inside a
// box, the robot folded into itself, primitives 1 mm into and 1 mm off the head, the beam through a plate
// with and without a hole; segment tests against brute force and sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/collision/world.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <limits>
#include <string>
#include <vector>

#include "collision/collision_test_util.hpp"

namespace laserseq::collision {
namespace {

using testing::config_deg;
using testing::home;
using testing::kr120_capsules;
using testing::kr120_meshes;
using testing::kr120_world;

bool is_robot_part(std::string_view name) {
  for (int b = 0; b < kBodies; ++b)
    if (World::body_name(b) == name) return true;
  return false;
}

std::string describe(const std::vector<Contact>& v) {
  std::string s;
  for (const auto& c : v) {
    s.append("(").append(c.first).append(", ").append(c.second).append(") ");
  }
  return s;
}

// A frame at `origin` whose z axis is `dir`.
Pose frame_along(const Vec3& origin, const Vec3& dir) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dir.normalized()).toRotationMatrix();
  p.translation() = origin;
  return p;
}

// Options that skip sampling the allowed pairs and give the capsules' ones instead (see
// AllowedPairsAreTheAlwaysCollidingOnes; the meshes have none): for tests that build many worlds.
WorldOptions fixed_pairs() {
  WorldOptions o;
  o.compute_allowed_pairs = false;
  o.allowed_pairs = {{0, 2}, {3, 5}, {3, 6}, {4, 6}};
  return o;
}

// A box shape as a mesh.
Shape box_as_mesh(const std::string& name, const Vec3& size, const Pose& pose) {
  return make_shape(name, Mesh{std::make_shared<const TriangleMesh>(box_mesh(size))}, pose);
}

TEST(World, BoxBesideALinkTouchesOnlyWhenItReachesIt) {
  // The vertex of link_3's mesh farthest along its y axis, at the home pose, in the world.
  const auto& mesh = *std::get<Mesh>(kr120_meshes().links[3][0].geometry).mesh;
  const Vec3 extreme = *std::max_element(mesh.vertices.begin(), mesh.vertices.end(),
                                         [](const Vec3& a, const Vec3& b) { return a.y() < b.y(); });
  const World probe = kr120_world(kr120_meshes(), {});
  const Pose link3 = probe.body_poses(home())[3];
  const Vec3 side = link3.linear().col(1);
  Workspace ws;
  for (const bool primitive : {true, false}) {
    // A 0.1 m cube whose near face is 1 cm inside the extreme vertex: it touches link_3.
    const Pose in(Eigen::Translation3d(link3 * extreme + (0.05 - 0.01) * side));
    const Pose out(Eigen::Translation3d(link3 * extreme + (0.05 + 0.01) * side));
    auto box = [&](const Pose& p) {
      return primitive ? make_shape("box", Box{Vec3::Constant(0.1)}, p) : box_as_mesh("box", Vec3::Constant(0.1), p);
    };
    const World touching = kr120_world(kr120_meshes(), {box(in)}, fixed_pairs());
    const auto c = touching.first_contact(home(), ws);
    ASSERT_TRUE(c.has_value()) << primitive;
    EXPECT_EQ(c->first, "link_3");
    EXPECT_EQ(c->second, "box");
    EXPECT_TRUE(touching.in_collision(home(), ws));
    const World apart = kr120_world(kr120_meshes(), {box(out)}, fixed_pairs());
    EXPECT_FALSE(apart.first_contact(home(), ws).has_value()) << describe(apart.contacts(home()));
  }
  // The capsule of link_3: a box 1 cm into it and 1 cm off it.
  const World caps = kr120_world(kr120_capsules(), {});
  const Pose axis = caps.body_poses(home())[3];
  const double r = kKr120CapsuleRadii[3];
  const Vec3 mid = axis * Vec3(0.5, 0, -0.0205);
  const Vec3 up = axis.linear().col(2);
  const World c_in = kr120_world(kr120_capsules(), {make_shape("box", Box{Vec3::Constant(0.1)},
                                                               Pose(Eigen::Translation3d(mid + (r + 0.04) * up)))});
  const World c_out = kr120_world(kr120_capsules(), {make_shape("box", Box{Vec3::Constant(0.1)},
                                                                Pose(Eigen::Translation3d(mid + (r + 0.06) * up)))});
  ASSERT_TRUE(c_in.first_contact(home(), ws).has_value());
  EXPECT_EQ(c_in.first_contact(home(), ws)->first, "link_3");
  EXPECT_FALSE(c_out.first_contact(home(), ws).has_value()) << describe(c_out.contacts(home()));
}

TEST(World, ALinkWhollyInsideABoxCollides) {
  // A 3 m cube around the whole robot touches no mesh triangle: the box is solid all the same.
  const World w = kr120_world(kr120_meshes(), {make_shape("hall", Box{Vec3::Constant(3.0)},
                                                           Pose(Eigen::Translation3d(1.0, 0, 1.0)))});
  Workspace ws;
  const auto c = w.first_contact(home(), ws);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->second, "hall");
  EXPECT_EQ(w.contacts(home()).size(), 8u);  // every link and the head
}

TEST(World, FoldedRobotCollidesWithItself) {
  // a2 near upright, a3 at +155°: the forearm folds back onto the upper arm, the head into link_2.
  const Config folded = config_deg({0, -5, 155, 0, 125, 0});
  Workspace ws;
  for (const World& w : {kr120_world(kr120_meshes(), {}), kr120_world(kr120_capsules(), {})}) {
    const auto c = w.first_contact(folded, ws);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(is_robot_part(c->first) && is_robot_part(c->second)) << c->first << " " << c->second;
    const auto all = w.contacts(folded);
    EXPECT_NE(std::find_if(all.begin(), all.end(),
                           [](const Contact& x) { return x.first == "link_2" && x.second == "head"; }),
              all.end())
        << describe(all);
  }
}

TEST(World, NoSelfCollisionAtHomeAndTypicalConfigurations) {
  const std::vector<Config> typical{
      config_deg({0, 0, 0, 0, 0, 0}),        home(),
      config_deg({30, -60, 60, 0, 60, 0}),   config_deg({-45, -100, 120, 90, 45, -90}),
      config_deg({90, -30, 20, 0, 90, 0}),   config_deg({0, -120, 150, 0, 0, 0}),
      config_deg({0, -90, 90, 180, 60, 0}),  config_deg({160, -45, 45, -30, -60, 100}),
  };
  Workspace ws;
  for (const World& w : {kr120_world(kr120_meshes(), {}), kr120_world(kr120_capsules(), {})})
    for (const Config& q : typical)
      EXPECT_FALSE(w.first_contact(q, ws).has_value()) << q.transpose() << ": " << describe(w.contacts(q));
}

TEST(World, AllowedPairsAreTheAlwaysCollidingOnes) {
  // Capsules: the base against link_2 (the shoulder sits in the base capsule) and the wrist, where the
  // capsules of links 3 to 6 meet at the wrist centre, always touch; the meshes have no such pair.
  const std::vector<BodyPair> expect{{0, 2}, {3, 5}, {3, 6}, {4, 6}};
  const World a = kr120_world(kr120_capsules(), {});
  const World b = kr120_world(kr120_capsules(), {});
  EXPECT_EQ(a.allowed_pairs(), expect);
  EXPECT_EQ(b.allowed_pairs(), a.allowed_pairs());  // deterministic
  EXPECT_EQ(a.allowed_pairs().size() + a.checked_pairs().size(), 21u);  // the non-adjacent pairs of 8 bodies
  for (const auto& p : a.checked_pairs()) EXPECT_GE(p.b - p.a, 2);
  EXPECT_TRUE(kr120_world(kr120_meshes(), {}).allowed_pairs().empty());
  // Without the computed pairs those pairs collide at home; a user's pair is never checked.
  WorldOptions raw;
  raw.compute_allowed_pairs = false;
  const World r = kr120_world(kr120_capsules(), {}, raw);
  const auto contacts = r.contacts(home());
  EXPECT_EQ(contacts.size(), 4u) << describe(contacts);
  raw.allowed_pairs = expect;
  EXPECT_TRUE(kr120_world(kr120_capsules(), {}, raw).contacts(home()).empty());
  EXPECT_EQ(kr120_world(kr120_capsules(), {}, raw).allowed_pairs(), expect);
}

TEST(World, PrimitivesOneMillimetreIntoOrOffTheHead) {
  // The head housing at home: 0.25 × 0.2 × 0.2 m, its +x face 0.125 m from the head axis.
  const World probe = kr120_world(kr120_capsules(), {});
  const Pose head = probe.body_poses(home())[kHead];
  Workspace ws;
  for (const double gap : {-0.001, 0.001}) {
    const Vec3 face = head * Vec3(0.125 + gap, 0, -0.1);
    const Vec3 out = head.linear().col(0);
    std::vector<std::pair<std::string, Shape>> cases;
    Pose along_x = frame_along(face + 0.05 * out, out);
    cases.emplace_back("sphere", make_shape("sphere", Sphere{0.05}, Pose(Eigen::Translation3d(face + 0.05 * out))));
    cases.emplace_back("box", make_shape("box", Box{Vec3::Constant(0.1)}, along_x));
    cases.emplace_back("cylinder", make_shape("cylinder", Cylinder{0.03, 0.1}, along_x));
    cases.emplace_back("capsule", make_shape("capsule", Capsule{0.02, 0.06}, along_x));
    cases.emplace_back("mesh", box_as_mesh("mesh", Vec3::Constant(0.1), along_x));
    for (const auto& [what, shape] : cases) {
      for (const bool capsules : {true, false}) {
        const World w = kr120_world(capsules ? kr120_capsules() : kr120_meshes(), {shape}, fixed_pairs());
        const auto c = w.first_contact(home(), ws);
        if (gap < 0) {
          ASSERT_TRUE(c.has_value()) << what;
          EXPECT_EQ(c->first, "head") << what;
          EXPECT_EQ(c->second, what);
        } else {
          EXPECT_FALSE(c.has_value()) << what << " " << describe(w.contacts(home()));
        }
      }
    }
  }
  // A small mesh wholly inside the housing touches no face: it collides by containment.
  const World inside = kr120_world(kr120_capsules(), {box_as_mesh("chip", Vec3::Constant(0.02), head * Pose(Eigen::Translation3d(0, 0, -0.1)))});
  ASSERT_TRUE(inside.first_contact(home(), ws).has_value());
  EXPECT_EQ(inside.first_contact(home(), ws)->second, "chip");
}

TEST(World, CapsulesAgainstTheHeadMatchSampledDistances) {
  // Random capsules and spheres near the head housing (a box): contact iff the distance of their axis
  // segment to the box is at most the radius, the distance found by dense sampling of the segment.
  const World probe = kr120_world(kr120_capsules(), {});
  const Pose head = probe.body_poses(home())[kHead];
  const Pose box = head * Pose(Eigen::Translation3d(0, 0, -0.1));  // the housing's centre
  const Vec3 h(0.125, 0.1, 0.1);
  Rng rng(21);
  int decided = 0, touching = 0;
  for (int k = 0; k < 300; ++k) {
    const double r = rng.uniform(0.005, 0.05), len = k % 4 == 0 ? 0.0 : rng.uniform(0.01, 0.3);
    const Pose local = testing::pose(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
                                     rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    double d2 = std::numeric_limits<double>::infinity();
    constexpr int n = 4000;
    for (int i = 0; i <= n; ++i) {
      const Vec3 p = local * Vec3(0, 0, len * (static_cast<double>(i) / n - 0.5));
      d2 = std::min(d2, (p - p.cwiseMax(-h).cwiseMin(h)).squaredNorm());
    }
    const double d = std::sqrt(d2);
    if (std::abs(d - r) < 1e-4) continue;  // too close to call by sampling
    ++decided;
    const Shape s = len == 0 ? make_shape("obj", Sphere{r}, box * local) : make_shape("obj", Capsule{r, len}, box * local);
    const World w = kr120_world(kr120_capsules(), {s}, fixed_pairs());  // a contact's names live in its world
    const auto all = w.contacts(home());
    const bool hit = std::any_of(all.begin(), all.end(), [](const Contact& c) { return c.first == "head"; });
    EXPECT_EQ(hit, d <= r) << k << " d " << d << " r " << r;
    touching += d <= r;
  }
  EXPECT_GT(decided, 290);
  EXPECT_GT(touching, 20);
  EXPECT_LT(touching, 280);
}

TEST(World, BeamThroughAPlateWithAndWithoutAHole) {
  const World probe = kr120_world(kr120_capsules(), {});
  const Config q = home();
  const Vec3 exit = probe.body_poses(q)[kHead].translation();
  const Vec3 focus = probe.focus(q).translation();
  EXPECT_NEAR((focus - exit).norm(), 0.5, 1e-12);  // working distance at u = 0
  const Pose mid = frame_along(0.5 * (exit + focus), focus - exit);
  // A 0.3 m square plate 10 mm thick, with a 40 mm square hole in the middle: four bars around it.
  TriangleMesh holed;
  const double w = 0.3, hole = 0.04, t = 0.01, bar = 0.5 * (w - hole);
  const std::array<std::pair<Vec3, Vec3>, 4> bars{{{Vec3(w, bar, t), Vec3(0, 0.5 * (hole + bar), 0)},
                                                    {Vec3(w, bar, t), Vec3(0, -0.5 * (hole + bar), 0)},
                                                    {Vec3(bar, hole, t), Vec3(0.5 * (hole + bar), 0, 0)},
                                                    {Vec3(bar, hole, t), Vec3(-0.5 * (hole + bar), 0, 0)}}};
  for (const auto& [size, at] : bars) {
    const TriangleMesh b = box_mesh(size).transformed(Eigen::Affine3d(Eigen::Translation3d(at)));
    const auto base = static_cast<std::uint32_t>(holed.vertices.size());
    holed.vertices.insert(holed.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto tri : b.triangles) holed.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
  }
  const auto holed_mesh = std::make_shared<const TriangleMesh>(holed);
  const World with_hole = kr120_world(kr120_capsules(), {make_shape("plate", Mesh{holed_mesh}, mid)});
  EXPECT_FALSE(with_hole.beam_obstruction(q).has_value());
  EXPECT_TRUE(with_hole.beam_clear(q));
  // The same plate moved sideways by 0.1 m: the beam meets a bar.
  const World shifted = kr120_world(kr120_capsules(), {make_shape("plate", Mesh{holed_mesh}, mid * Pose(Eigen::Translation3d(0.1, 0, 0)))});
  ASSERT_TRUE(shifted.beam_obstruction(q).has_value());
  EXPECT_EQ(*shifted.beam_obstruction(q), "plate");
  // Without a hole, as a mesh and as a box.
  for (const Shape& s : {box_as_mesh("plate", Vec3(w, w, t), mid), make_shape("plate", Box{Vec3(w, w, t)}, mid)}) {
    const World solid = kr120_world(kr120_capsules(), {s});
    ASSERT_TRUE(solid.beam_obstruction(q).has_value());
    EXPECT_EQ(*solid.beam_obstruction(q), "plate");
    EXPECT_FALSE(solid.beam_clear(q));
  }
  // A non-finite configuration never has a clear beam.
  Config nan = q;
  nan[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(with_hole.beam_clear(nan));
}

TEST(World, BeamStopsShortOfTheSpot) {
  const World probe = kr120_world(kr120_capsules(), {});
  const Config q = config_deg({10, -80, 100, 20, 40, -30}, 3, -4, 0.02);
  const Vec3 exit = probe.body_poses(q)[kHead].translation();
  const Pose spot = probe.focus(q);
  const Vec3 dir = spot.linear().col(2);
  EXPECT_LE((dir - (spot.translation() - exit).normalized()).norm(), 1e-2);  // the beam leaves near the pivot
  // A 20 mm plate behind the spot (the beam runs along +dir into it), its surface at the spot, 0.5 mm or
  // 2 mm in front of it: with the 1 mm margin, only the last blocks the beam.
  auto plate_at = [&](double before, const WorldOptions& o) {
    const Pose p = frame_along(spot.translation() + (0.01 - before) * dir, dir);
    return kr120_world(kr120_capsules(), {make_shape("workpiece", Box{Vec3(0.4, 0.4, 0.02)}, p)}, o);
  };
  EXPECT_TRUE(plate_at(0.0, {}).beam_clear(q));
  EXPECT_TRUE(plate_at(0.0005, {}).beam_clear(q));
  EXPECT_FALSE(plate_at(0.002, {}).beam_clear(q));
  EXPECT_EQ(plate_at(0.002, {}).beam_obstruction(q).value_or(""), "workpiece");
  WorldOptions no_margin;
  no_margin.beam_margin = 0.0;
  EXPECT_FALSE(plate_at(0.0005, no_margin).beam_clear(q));
}

// Brute force: does the segment cross the triangle? (plane crossing, then same-side tests)
bool brute_segment_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 n = (q - p).cross(r - p);
  const double da = n.dot(a - p), db = n.dot(b - p);
  if (da * db > 0 || da == db) return false;
  const Vec3 x = a + (da / (da - db)) * (b - a);
  const double s1 = n.dot((q - p).cross(x - p)), s2 = n.dot((r - q).cross(x - q)), s3 = n.dot((p - r).cross(x - r));
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

TEST(World, SegmentAgainstAMeshMatchesBruteForce) {
  const auto mesh = std::get<Mesh>(kr120_meshes().links[2][0].geometry).mesh;
  const Pose place = testing::pose(1.0, -0.5, 0.3, 0.2, -0.1, 0.7);
  const World w = kr120_world(kr120_capsules(), {make_shape("link", Mesh{mesh}, place)});
  const auto box = mesh->bounds();
  Rng rng(11);
  int hits = 0;
  for (int k = 0; k < 600; ++k) {
    Vec3 a, b;
    for (int c = 0; c < 3; ++c) {
      a[c] = rng.uniform(box.min()[c] - 0.2, box.max()[c] + 0.2);
      b[c] = rng.uniform(box.min()[c] - 0.2, box.max()[c] + 0.2);
    }
    if (k % 3 == 0) b = a + 0.05 * (b - a).normalized();  // short segments too
    bool expect = false;
    for (std::size_t t = 0; t < mesh->size() && !expect; ++t)
      expect = brute_segment_triangle(a, b, mesh->corner(t, 0), mesh->corner(t, 1), mesh->corner(t, 2));
    hits += expect;
    EXPECT_EQ(w.segment_obstruction(place * a, place * b).has_value(), expect) << k;
  }
  EXPECT_GT(hits, 120);
  EXPECT_LT(hits, 480);
}

TEST(World, SegmentAgainstPrimitivesMatchesSampling) {
  const Pose place = testing::pose(0.4, 0.2, -0.3, 0.5, 0.3, -0.2);
  const std::vector<Shape> shapes{make_shape("box", Box{Vec3(0.3, 0.2, 0.1)}, place),
                                  make_shape("sphere", Sphere{0.15}, place),
                                  make_shape("cylinder", Cylinder{0.1, 0.3}, place),
                                  make_shape("capsule", Capsule{0.08, 0.25}, place)};
  // Signed distance-like inside tests, with a slack s (grows the shape).
  auto inside = [](const Shape& s, const Vec3& p, double slack) {
    if (const auto* b = std::get_if<Box>(&s.geometry)) return (p.cwiseAbs() - 0.5 * b->size).maxCoeff() <= slack;
    if (const auto* sp = std::get_if<Sphere>(&s.geometry)) return p.norm() <= sp->radius + slack;
    if (const auto* c = std::get_if<Cylinder>(&s.geometry))
      return std::abs(p.z()) <= 0.5 * c->length + slack && std::hypot(p.x(), p.y()) <= c->radius + slack;
    const auto& c = std::get<Capsule>(s.geometry);
    return (p - Vec3(0, 0, std::clamp(p.z(), -0.5 * c.length, 0.5 * c.length))).norm() <= c.radius + slack;
  };
  Rng rng(12);
  for (const Shape& s : shapes) {
    const World w = kr120_world(kr120_capsules(), {s}, fixed_pairs());
    int decided = 0;
    for (int k = 0; k < 400; ++k) {
      Vec3 a, b;
      for (int c = 0; c < 3; ++c) {
        a[c] = rng.uniform(-0.4, 0.4);
        b[c] = rng.uniform(-0.4, 0.4);
      }
      constexpr int n = 2000;
      const double step = (b - a).norm() / n;
      bool in_shrunk = false, in_grown = false;
      for (int i = 0; i <= n; ++i) {
        const Vec3 p = a + (static_cast<double>(i) / n) * (b - a);
        in_shrunk = in_shrunk || inside(s, p, -1e-9);
        in_grown = in_grown || inside(s, p, step);
      }
      const bool got = w.segment_obstruction(place * a, place * b).has_value();
      if (in_shrunk) {
        EXPECT_TRUE(got) << s.name << " " << k;
      }
      if (!in_grown) {
        EXPECT_FALSE(got) << s.name << " " << k;
      }
      decided += in_shrunk || !in_grown;
    }
    EXPECT_GT(decided, 390) << s.name;
  }
}

// The environment's broad phase (a tree over the objects) against one-by-one answers: 300 small boxes
// scattered around the robot, random configurations and segments. Collision: first_contact exists exactly
// when contacts() (which tests every object) finds one, and names one of those. Segments: the obstruction
// is the first box in the cell's order that the segment meets, by a slab test here.
TEST(World, ManyObjectsAnswerAsOneByOne) {
  Rng rng(21);
  std::vector<Shape> env;
  std::vector<std::pair<Pose, Vec3>> boxes;  // pose, half sides
  for (int k = 0; k < 300; ++k) {
    const Pose p = testing::pose(rng.uniform(-0.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 2.5),
                                 rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Vec3 size(rng.uniform(0.02, 0.2), rng.uniform(0.02, 0.2), rng.uniform(0.02, 0.2));
    env.push_back(make_shape("box" + std::to_string(k), Box{size}, p));
    boxes.emplace_back(p, 0.5 * size);
  }
  const World w = kr120_world(kr120_capsules(), env, fixed_pairs());
  ASSERT_EQ(w.environment_size(), 300u);
  Workspace ws;
  const auto lim = kinematics::kr120r2500pro_chain().limits();  // a copy: the chain is a temporary
  int colliding = 0;
  for (int k = 0; k < 300; ++k) {
    Config q = Config::Zero();
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
    const auto first = w.first_contact(q, ws);
    const auto all = w.contacts(q);
    const bool env_contact =
        std::any_of(all.begin(), all.end(), [](const Contact& c) { return c.second.starts_with("box"); });
    ASSERT_EQ(first.has_value(), !all.empty()) << k << ": " << describe(all);
    if (first) {
      colliding += env_contact;
      EXPECT_TRUE(std::any_of(all.begin(), all.end(),
                              [&](const Contact& c) { return c.first == first->first && c.second == first->second; }))
          << k << ": (" << first->first << ", " << first->second << ") not in " << describe(all);
    }
  }
  EXPECT_GT(colliding, 30);
  int blocked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 a(rng.uniform(-0.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 2.5));
    const Vec3 b = a + rng.uniform(0.05, 1.5) * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    std::string expect;
    for (std::size_t i = 0; i < boxes.size() && expect.empty(); ++i) {
      const Pose inv = boxes[i].first.inverse(Eigen::Isometry);
      const Vec3 pa = inv * a, d = inv * b - pa;
      double t0 = 0, t1 = 1;
      for (int c = 0; c < 3 && t0 <= t1; ++c) {
        const double h = boxes[i].second[c];
        if (d[c] == 0) {
          if (std::abs(pa[c]) > h) t0 = 2;
          continue;
        }
        double lo = (-h - pa[c]) / d[c], hi = (h - pa[c]) / d[c];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo);
        t1 = std::min(t1, hi);
      }
      if (t0 <= t1) expect = "box" + std::to_string(i);
    }
    const auto got = w.segment_obstruction(a, b);
    blocked += !expect.empty();
    EXPECT_EQ(got ? std::string(*got) : std::string(), expect) << k;
  }
  EXPECT_GT(blocked, 200);
  EXPECT_LT(blocked, 1800);
  // The beam from known poses (flange and spot, as the connectivity step passes them) = the beam from q.
  int beams_blocked = 0;
  for (int k = 0; k < 2000; ++k) {
    Config q = Config::Zero();
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
    q[6] = rng.uniform(-0.3, 0.3);
    q[7] = rng.uniform(-0.3, 0.3);
    q[8] = rng.uniform(-0.05, 0.05);
    const Pose flange = w.body_poses(q)[kLinks - 1] * w.chain().tip();
    const auto from_q = w.beam_obstruction(q);
    const auto known = w.beam_obstruction(flange, w.focus(q).translation());
    beams_blocked += from_q.has_value();
    ASSERT_EQ(from_q.has_value(), known.has_value()) << k;
    if (from_q) {
      EXPECT_EQ(*from_q, *known) << k;
    }
  }
  EXPECT_GT(beams_blocked, 50);
}

TEST(World, NonFiniteConfigurationsAreContacts) {
  const World w = kr120_world(kr120_capsules(), {});
  Workspace ws;
  Config q = home();
  q[2] = std::numeric_limits<double>::infinity();
  const auto c = w.first_contact(q, ws);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->first, "configuration");
}

TEST(World, InvalidInputIsAnError) {
  auto expect_error = [](auto&& build, const std::string& fragment) {
    try {
      (void)build();
      ADD_FAILURE() << "no error, expected " << fragment;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error([] { return kr120_world(kr120_capsules(), {make_shape("b", Box{Vec3(0.1, -0.1, 0.1)})}); },
               "b: box side must be positive");
  expect_error([] { return kr120_world(kr120_capsules(), {make_shape("m", Mesh{})}); },
               "the mesh of \"m\" is missing");
  expect_error(
      [] {
        Pose scaled = Pose::Identity();
        scaled.linear() *= 2.0;
        return kr120_world(kr120_capsules(), {make_shape("s", Sphere{0.1}, scaled)});
      },
               "pose of \"s\" is not a finite rigid transform");
  WorldOptions o;
  o.always_fraction = 0;
  expect_error([&] { return kr120_world(kr120_capsules(), {}, o); }, "always_fraction must lie in (0, 1]");
  o = WorldOptions{};
  o.allowed_pairs = {{3, 9}};
  expect_error([&] { return kr120_world(kr120_capsules(), {}, o); }, "allowed pair (3, 9)");
  o = WorldOptions{};
  o.beam_margin = -1;
  expect_error([&] { return kr120_world(kr120_capsules(), {}, o); }, "beam_margin must be >= 0");
}

}  // namespace
}  // namespace laserseq::collision
