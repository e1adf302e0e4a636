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
#include <span>
#include <string>
#include <vector>

#include "collision/collision_test_util.hpp"

namespace laserseq::collision {
namespace {

using testing::Config;
using testing::config_deg;
using testing::home;
using testing::kr120_capsules;
using testing::kr120_meshes;
using testing::kr120_world;

bool is_robot_part(const World& w, std::string_view name) {
  for (int b = 0; b < w.bodies(); ++b)
    if (w.body_name(b) == name) return true;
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
    EXPECT_TRUE(is_robot_part(w, c->first) && is_robot_part(w, c->second)) << c->first << " " << c->second;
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
  const Pose head = probe.body_poses(home())[probe.head_body()];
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
  const Pose head = probe.body_poses(home())[probe.head_body()];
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
  const Vec3 exit = probe.body_poses(q)[probe.head_body()].translation();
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
  const Vec3 exit = probe.body_poses(q)[probe.head_body()].translation();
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
    const Pose flange = w.body_poses(q)[static_cast<std::size_t>(w.head_body()) - 1] * w.robot().tip();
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

// ---- Any robot that exposes its link frames: a KR 120 on a linear track (7 robot joints, 8 links, 10
// joints with the scanner).

using testing::Config10;
using testing::kr120_arm;
using testing::kr120_on_track;
using testing::track_config;

// The track robot's world: its capsules (named "rail", "carriage", "link_1" … "link_6"), the default head.
World track_world(const std::vector<Shape>& environment, const WorldOptions& options = {}) {
  const RobotLinks robot(kr120_on_track(), testing::track_link_names());
  return World(robot, Pose::Identity(), kinematics::TwoMirrorScanner{}, robot_capsules(robot, testing::track_radii()),
               {HeadHousing{}.shape()}, environment, options);
}

// The carriage's pose (= the arm's base) for a track position, written independently of the chain.
Pose carriage(double track) { return Pose(Eigen::Translation3d(track, 0, testing::kCarriageHeight)); }

// Random configurations of the track cell within the joint limits, and boxes and spheres around its reach.
std::vector<Config10> track_configurations(std::uint64_t seed, std::size_t n) {
  const auto lim = kr120_on_track().limits();
  Rng rng(seed);
  std::vector<Config10> qs(n);
  for (auto& q : qs) {
    for (int j = 0; j < 7; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
    q[7] = rng.uniform(-0.17, 0.17);
    q[8] = rng.uniform(-0.17, 0.17);
    q[9] = rng.uniform(-0.05, 0.05);
  }
  return qs;
}
std::vector<Shape> obstacles(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<Shape> env;
  for (int k = 0; k < n; ++k) {
    const Pose p = testing::pose(rng.uniform(-1.5, 5.0), rng.uniform(-2.5, 2.5), rng.uniform(-0.2, 2.8),
                                 rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    if (k % 3 == 2)
      env.push_back(make_shape("ball" + std::to_string(k), Sphere{rng.uniform(0.05, 0.3)}, p));
    else
      env.push_back(make_shape("box" + std::to_string(k),
                               Box{Vec3(rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6))}, p));
  }
  return env;
}

TEST(TrackWorld, BodiesNamesAndPairs) {
  const World w = track_world({});
  EXPECT_EQ(w.dof(), 10);
  EXPECT_EQ(w.bodies(), 9);
  EXPECT_EQ(w.head_body(), 8);
  const auto names = testing::track_link_names();
  for (int b = 0; b < 8; ++b) EXPECT_EQ(w.body_name(b), names[static_cast<std::size_t>(b)]);
  EXPECT_EQ(w.body_name(8), "head");
  EXPECT_EQ(w.body_name(9), "");
  EXPECT_EQ(w.body_name(-1), "");
  // Without names, the links are "link_0" … "link_7".
  const World unnamed(kr120_on_track(), Pose::Identity(), kinematics::TwoMirrorScanner{},
                      robot_capsules(kr120_on_track(), testing::track_radii()), {HeadHousing{}.shape()}, {});
  EXPECT_EQ(unnamed.body_name(0), "link_0");
  EXPECT_EQ(unnamed.body_name(7), "link_7");
  EXPECT_EQ(unnamed.body_name(8), "head");
  // Every non-adjacent pair of the 9 bodies is either checked or allowed; the computed ones are
  // deterministic; the adjacent ones (the head next to link_6) never appear.
  EXPECT_EQ(w.allowed_pairs().size() + w.checked_pairs().size(), 28u);
  EXPECT_EQ(track_world({}).allowed_pairs(), w.allowed_pairs());
  for (const auto& p : w.checked_pairs()) EXPECT_GE(p.b - p.a, 2);
  for (const auto& p : w.allowed_pairs()) EXPECT_GE(p.b - p.a, 2);
  // The carriage's capsule holds the shoulder as the KR 120's base capsule does: carriage–link_2 is allowed.
  EXPECT_NE(std::find(w.allowed_pairs().begin(), w.allowed_pairs().end(), BodyPair{1, 3}), w.allowed_pairs().end());
  // A user's pair beyond the 9 bodies is an error naming the count.
  WorldOptions o;
  o.allowed_pairs = {{2, 9}};
  try {
    (void)track_world({}, o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("allowed pair (2, 9) is not two bodies 0 <= a < b < 9"), std::string::npos)
        << e.what();
  }
}

TEST(TrackWorld, TheHeadFollowsTheFlange) {
  const World w = track_world({});
  const kinematics::OpwModel arm = kinematics::kuka_kr120r2500pro();  // the closed form, not the chain
  const kinematics::TwoMirrorScanner scanner;
  for (const Config10& q : track_configurations(31, 200)) {
    const Pose flange = carriage(q[0]) * arm.forward(q.segment<6>(1));
    const auto poses = w.body_poses(q);
    ASSERT_EQ(poses.size(), 9u);
    EXPECT_LE((w.flange(q).matrix() - flange.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((poses[8].matrix() - (flange * scanner.mount()).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((w.focus(q).matrix() - (flange * scanner.beam(q.tail<3>())).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    // The rail stays put, the carriage rides the track, the arm's links are its chain's moved with it.
    EXPECT_TRUE(poses[0].isApprox(Pose::Identity(), 1e-15));
    EXPECT_LE((poses[1].matrix() - carriage(q[0]).matrix()).cwiseAbs().maxCoeff(), 1e-15);
    const auto links = kr120_arm().link_frames(q.segment<6>(1));
    for (std::size_t i = 1; i < 7; ++i)
      EXPECT_LE((poses[i + 1].matrix() - (carriage(q[0]) * links[i]).matrix()).cwiseAbs().maxCoeff(), 1e-12) << i;
  }
}

// Oracle 1: the arm's part of the track world is the KR 120's 6-axis world with its base on the carriage.
// With no pairs allowed, the contacts of the track world that do not involve the rail are exactly (same
// pairs, same order) those of a 6-axis world built on the arm's chain at the carriage's pose.
TEST(TrackWorld, ContactsAreThoseOfTheArmOnItsCarriage) {
  const std::vector<Shape> env = obstacles(41, 25);
  const std::vector<std::string> names = testing::track_link_names();
  const std::vector<double> track_radii = testing::track_radii();
  const RobotLinks arm(kr120_arm(), std::vector<std::string>(names.begin() + 1, names.end()));
  const std::vector<double> radii(track_radii.begin() + 1, track_radii.end());
  // The arm's computed allowed pairs, given to both worlds (shifted by the rail for the track's).
  const World probe(arm, Pose::Identity(), kinematics::TwoMirrorScanner{}, robot_capsules(arm, radii),
                    {HeadHousing{}.shape()}, {});
  WorldOptions arm_options, track_options;
  arm_options.compute_allowed_pairs = track_options.compute_allowed_pairs = false;
  arm_options.allowed_pairs = probe.allowed_pairs();
  for (const BodyPair& p : probe.allowed_pairs()) track_options.allowed_pairs.push_back({p.a + 1, p.b + 1});
  ASSERT_FALSE(arm_options.allowed_pairs.empty());
  const World track = track_world(env, track_options);
  int with_env = 0, with_self = 0, free = 0;
  for (const Config10& q : track_configurations(42, 150)) {
    const World on_carriage(arm, carriage(q[0]), kinematics::TwoMirrorScanner{}, robot_capsules(arm, radii),
                            {HeadHousing{}.shape()}, env, arm_options);
    const std::vector<Contact> expect = on_carriage.contacts(q.tail<9>().eval());
    std::vector<Contact> got;
    for (const Contact& c : track.contacts(q))
      if (c.first != "rail" && c.second != "rail") got.push_back(c);
    ASSERT_EQ(describe(got), describe(expect)) << q.transpose();
    for (const Contact& c : got) ++(c.second.starts_with("box") || c.second.starts_with("ball") ? with_env : with_self);
    free += got.empty();
  }
  EXPECT_GT(with_env, 20);
  EXPECT_GT(with_self, 5);
  EXPECT_GT(free, 20);
}

// Oracle 2: every part of the robot (the rail, the carriage, the links, the head) placed by hand as a fixed
// shape, the obstacles made the moving part (on a one-joint probe): the same robot–obstacle contacts.
TEST(TrackWorld, EnvironmentContactsEqualIndependentlyPlacedShapes) {
  const std::vector<Shape> env = obstacles(51, 30);
  const World track = track_world(env);
  const RobotGeometry caps = robot_capsules(RobotLinks(kr120_on_track(), testing::track_link_names()),
                                            testing::track_radii());
  const kinematics::OpwModel opw = kinematics::kuka_kr120r2500pro();
  // The probe: one prismatic joint that does not move at 0, the obstacles on its link.
  std::array<kinematics::ChainJoint, 1> pj;
  pj[0].type = kinematics::JointType::kPrismatic;
  const kinematics::SerialChain<1> probe(pj, Pose::Identity(), kinematics::JointLimits<1>::symmetric(1.0, 1.0));
  RobotGeometry probe_geometry;
  probe_geometry.links = {{}, env};
  WorldOptions o;
  o.compute_allowed_pairs = false;
  int touching = 0, total = 0;
  for (const Config10& q : track_configurations(52, 120)) {
    // The parts by hand: the rail at the origin, the carriage on the track, the links by the arm's chain
    // from the carriage, the head from the closed-form flange.
    const Pose base = carriage(q[0]);
    const auto arm_frames = kr120_arm().link_frames(q.segment<6>(1));
    std::vector<Shape> parts;
    auto place = [&](const std::vector<Shape>& shapes, const Pose& at) {
      for (const Shape& s : shapes) parts.push_back(make_shape(s.name, s.geometry, at * s.pose));
    };
    place(caps.links[0], Pose::Identity());
    place(caps.links[1], base);
    for (std::size_t i = 1; i < 7; ++i) place(caps.links[i + 1], base * arm_frames[i]);
    place({HeadHousing{}.shape()}, base * opw.forward(q.segment<6>(1)) * kinematics::TwoMirrorScanner{}.mount());
    const World oracle(probe, Pose::Identity(), kinematics::TwoMirrorScanner{}, probe_geometry, {}, parts, o);
    std::vector<std::string> expect, got;
    for (const Contact& c : oracle.contacts(Eigen::Vector4d::Zero()))
      expect.push_back(std::string(c.second) + "|" + std::string(c.first));
    for (const Contact& c : track.contacts(q))
      if (c.second.starts_with("box") || c.second.starts_with("ball"))
        got.push_back(std::string(c.first) + "|" + std::string(c.second));
    std::sort(expect.begin(), expect.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expect) << q.transpose();
    touching += !got.empty();
    total += static_cast<int>(got.size());
    // first_contact reports one of them (or a self-contact) exactly when there is any.
    Workspace ws;
    const auto first = track.first_contact(q, ws);
    if (!got.empty()) {
      ASSERT_TRUE(first.has_value());
    }
  }
  EXPECT_GT(touching, 20);
  EXPECT_LT(touching, 115);
  EXPECT_GT(total, 40);
}

TEST(TrackWorld, TheBeamFromKnownPosesIsTheBeamFromQ) {
  // A plate under the track cell's reach, hit by some beams.
  std::vector<Shape> env = obstacles(61, 40);
  const World w = track_world(env);
  int blocked = 0;
  for (const Config10& q : track_configurations(62, 2000)) {
    const auto from_q = w.beam_obstruction(q);
    const auto known = w.beam_obstruction(w.flange(q), w.focus(q).translation());
    ASSERT_EQ(from_q.has_value(), known.has_value());
    if (from_q) {
      EXPECT_EQ(*from_q, *known);
    }
    blocked += from_q.has_value();
  }
  EXPECT_GT(blocked, 20);
}

TEST(TrackWorld, AWrongSizeJointVectorIsAContactNotAnAccident) {
  const World w = track_world(obstacles(71, 10));
  Workspace ws;
  const Config10 q = track_config(1.0, {0, -90, 90, 0, 0, 0});
  ASSERT_FALSE(w.first_contact(q, ws).has_value()) << describe(w.contacts(q));
  // Through any size and kind of vector: 9 joints (the 6-axis cell's), 11, dynamic, a block.
  const Eigen::Matrix<double, 9, 1> nine = q.tail<9>();
  const Eigen::Matrix<double, 11, 1> eleven = (Eigen::Matrix<double, 11, 1>() << q, 0.0).finished();
  const Eigen::VectorXd dynamic = q;
  for (const auto& c :
       {w.first_contact(nine, ws), w.first_contact(eleven, ws), w.first_contact(eleven.head<9>(), ws)}) {
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->first, "configuration");
    EXPECT_EQ(c->second, "wrong number of joints");
  }
  EXPECT_FALSE(w.first_contact(dynamic, ws).has_value());
  EXPECT_FALSE(w.first_contact(eleven.head<10>(), ws).has_value());
  EXPECT_EQ(w.beam_obstruction(nine).value_or(""), "configuration with the wrong number of joints");
  EXPECT_FALSE(w.beam_clear(eleven));
  ASSERT_EQ(w.contacts(nine).size(), 1u);
  EXPECT_EQ(w.contacts(nine)[0].second, "wrong number of joints");
  EXPECT_FALSE(w.focus(nine).matrix().allFinite());
  EXPECT_FALSE(w.flange(nine).matrix().allFinite());
  EXPECT_THROW((void)w.body_poses(nine), Error);
  // Body poses of the wrong count.
  const auto poses = w.body_poses(q);
  EXPECT_FALSE(w.first_contact(std::span<const Pose>(poses), ws).has_value());
  const auto c = w.first_contact(std::span<const Pose>(poses).first(8), ws);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->second, "wrong number of bodies");
  // Not finite.
  Config10 nan = q;
  nan[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(w.first_contact(nan, ws).value_or(Contact{}).second, "not finite");
  EXPECT_EQ(w.beam_obstruction(nan).value_or(""), "configuration not finite");
}

TEST(TrackWorld, AGeometryOfTheWrongLinkCountIsAnError) {
  try {
    (void)World(kr120_on_track(), Pose::Identity(), kinematics::TwoMirrorScanner{}, kr120_capsules(),
                {HeadHousing{}.shape()}, {});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("7 shape lists for a robot of 8 links"), std::string::npos) << e.what();
  }
}

// A system with robot(), scanner() and base(): make_world places the robot where the system does.
TEST(TrackWorld, MakeWorldFromASystem) {
  struct TrackSystem {
    kinematics::SerialChain<7> r = kr120_on_track();
    kinematics::TwoMirrorScanner s;
    Pose b = testing::pose(0.5, -1.0, 0.1, 0, 0, 0.3);
    const kinematics::SerialChain<7>& robot() const { return r; }
    const kinematics::TwoMirrorScanner& scanner() const { return s; }
    const Pose& base() const { return b; }
  } sys;
  const World w = make_world(sys, robot_capsules(sys.robot(), testing::track_radii()), {HeadHousing{}.shape()}, {});
  EXPECT_EQ(w.dof(), 10);
  const Config10 q = track_config(2.0, {20, -70, 80, 10, 30, 40}, 2, -3, 0.01);
  const Pose flange = sys.b * sys.r.forward(q.head<7>());
  EXPECT_LE((w.flange(q).matrix() - flange.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((w.focus(q).matrix() - (flange * sys.s.beam(q.tail<3>())).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(w.base().matrix(), sys.b.matrix());
}

}  // namespace
}  // namespace laserseq::collision
