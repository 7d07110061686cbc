// A model's hull (io/model_hull.h): every surface in order, mirrored only for symmetry xz.

#include "loftsman/io/model_hull.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/hull/hydrostatics.h"
#include "support/hull_shapes.h"

namespace loftsman {
namespace {

const testing::Box kBox;  // 40 x 10 x 6, open deck

Model box_model(bool half, SymmetryPlane symmetry) {
  Model m;
  m.symmetry = symmetry;
  const std::vector<TSpline> s = testing::box_surfaces(kBox, half, 2);
  for (std::size_t i = 0; i < s.size(); ++i)
    m.surfaces.push_back({"part" + std::to_string(i), s[i]});
  return m;
}

double volume_at(const HullModel& hull, double draft) {
  return hydrostatics(hull, {draft, 0, 0}).volume;
}

TEST(ModelHull, HalfMirroredForSymmetryXz) {
  const Model m = box_model(true, SymmetryPlane::kXZ);
  const HullModel hull = model_hull(m);
  EXPECT_TRUE(hull.symmetric());
  ASSERT_EQ(hull.n_surfaces(), m.surfaces.size());
  EXPECT_NEAR(volume_at(hull, 3), kBox.L * kBox.B * 3, 1e-9 * kBox.L * kBox.B * 3);
}

TEST(ModelHull, SurfacesInModelOrder) {
  const Model m = box_model(true, SymmetryPlane::kXZ);
  std::vector<TSpline> s;
  for (const NamedSurface& ns : m.surfaces) s.push_back(ns.surface);
  const HullModel direct = HullModel::from_tsplines(s, true);
  const HullModel hull = model_hull(m);
  ASSERT_EQ(hull.n_surfaces(), direct.n_surfaces());
  for (std::size_t i = 0; i < hull.n_surfaces(); ++i) {
    EXPECT_EQ(hull.orientation(i), direct.orientation(i)) << "surface " << i;
    EXPECT_EQ(hull.mesh(i).n_elements(), direct.mesh(i).n_elements()) << "surface " << i;
  }
  EXPECT_EQ(hull.open_edges().size(), direct.open_edges().size());
  EXPECT_EQ(volume_at(hull, 2.5), volume_at(direct, 2.5));
}

TEST(ModelHull, WholeUnlessSymmetryXz) {
  for (const SymmetryPlane p : {SymmetryPlane::kNone, SymmetryPlane::kXY, SymmetryPlane::kYZ}) {
    const HullModel hull = model_hull(box_model(false, p));
    EXPECT_FALSE(hull.symmetric()) << to_string(p);
    EXPECT_NEAR(volume_at(hull, 3), kBox.L * kBox.B * 3, 1e-9 * kBox.L * kBox.B * 3)
        << to_string(p);
  }
}

TEST(ModelHull, NoSurfaceIsInvalidInput) {
  Model m;
  m.symmetry = SymmetryPlane::kXZ;
  EXPECT_THROW(model_hull(m), InvalidInput);
}

}  // namespace
}  // namespace loftsman
