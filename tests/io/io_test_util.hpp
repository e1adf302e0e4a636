// Helpers shared by the io tests: editing a good file into a bad one, checking parse errors, and
// comparing contours.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <laserseq/core/error.hpp>
#include <laserseq/geometry/contour.hpp>
#include <string>
#include <vector>

namespace laserseq::io::testing {

// `base` with the occurrence of `from` replaced by `to`; `from` must occur in `base`, and exactly once.
inline std::string edited(const std::string& base, const std::string& from, const std::string& to) {
  const auto at = base.find(from);
  EXPECT_NE(at, std::string::npos) << "edit not found: " << from;
  if (at == std::string::npos) return base;
  EXPECT_EQ(base.find(from, at + 1), std::string::npos) << "ambiguous edit: " << from;
  std::string s = base;
  return s.replace(at, from.size(), to);
}

// `parse(text, source)` must throw a laserseq::Error whose message starts with "<source>:" and contains
// `fragment`.
template <class Parse>
void expect_parse_error(Parse&& parse, const std::string& text, const std::string& source,
                        const std::string& fragment) {
  try {
    (void)parse(text, source);
    ADD_FAILURE() << "no error, expected " << fragment;
  } catch (const laserseq::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(source + ":", 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

// The same contours: ids, closure, points within `point_tol`, normals within `normal_tol`, and the same
// process data.
inline void expect_same_contours(const std::vector<geometry::Contour>& a, const std::vector<geometry::Contour>& b,
                                 double point_tol, double normal_tol = 1e-15) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].id(), b[k].id());
    EXPECT_EQ(a[k].closed(), b[k].closed());
    ASSERT_EQ(a[k].size(), b[k].size()) << a[k].id();
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      EXPECT_LE((a[k].point(i) - b[k].point(i)).norm(), point_tol) << a[k].id() << " " << i;
      EXPECT_LE((a[k].normal(i) - b[k].normal(i)).norm(), normal_tol) << a[k].id() << " " << i;
    }
    const auto &p = a[k].process(), &q = b[k].process();
    EXPECT_NEAR(p.speed, q.speed, 1e-15) << a[k].id();
    EXPECT_EQ(p.incidence.shape, q.incidence.shape) << a[k].id();
    EXPECT_NEAR(p.incidence.travel_min, q.incidence.travel_min, 1e-15) << a[k].id();
    EXPECT_NEAR(p.incidence.travel_max, q.incidence.travel_max, 1e-15) << a[k].id();
    EXPECT_NEAR(p.incidence.work_min, q.incidence.work_min, 1e-15) << a[k].id();
    EXPECT_NEAR(p.incidence.work_max, q.incidence.work_max, 1e-15) << a[k].id();
    EXPECT_NEAR(p.incidence.cone, q.incidence.cone, 1e-15) << a[k].id();
    EXPECT_NEAR(p.rotation_min, q.rotation_min, 1e-15) << a[k].id();
    EXPECT_NEAR(p.rotation_max, q.rotation_max, 1e-15) << a[k].id();
  }
}

}  // namespace laserseq::io::testing
