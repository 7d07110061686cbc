#include "loftsman/knots/analysis_suitable.h"

#include <gtest/gtest.h>

#include "loftsman/knots/builders.h"
#include "loftsman/knots/validate.h"
#include "support/meshes.h"

namespace loftsman {
namespace {

VertexId at(const std::vector<std::array<int, 2>>& ij, int i, int j) {
  for (std::size_t v = 0; v < ij.size(); ++v)
    if (ij[v][0] == i && ij[v][1] == j) return VertexId(v);
  return VertexId();
}

TEST(AnalysisSuitable, TensorGridHasNoExtensions) {
  const TSpline ts = tspline_from_face_list(
      face_list_from_index_lines(full_grid_lines({0, 0, 1, 2, 3, 3}, {0, 0, 1, 2, 2})));
  EXPECT_TRUE(t_junction_extensions(ts).empty());
  EXPECT_TRUE(check_analysis_suitable(ts).suitable);
}

TEST(AnalysisSuitable, PartialLineExtensionsByHand) {
  // s-line at s = 2.5 (index 4) from t-index 2 to 4; t knots {0,0,1,2,3,4,4}. The upper
  // T-junction (t = 3) misses its +t edge: face extension up to the second t-line crossed, t = 4
  // (index 6, the clamped boundary); edge extension down to the first, t = 2. The lower one
  // (t = 1) symmetrically [0, 2]. Both are vertical (constant s), so nothing can cross.
  std::vector<std::array<int, 2>> ij;
  const TSpline ts =
      tspline_from_face_list(face_list_from_index_lines(testing::partial_line_mesh(), &ij));
  const auto ext = t_junction_extensions(ts);
  ASSERT_EQ(ext.size(), 2u);
  for (const auto& e : ext) {
    EXPECT_FALSE(e.along_s);
    EXPECT_EQ(e.across, 2.5);
    if (e.t_junction == at(ij, 4, 4)) {
      EXPECT_EQ(e.from, 2.0);
      EXPECT_EQ(e.to, 4.0);
    } else {
      EXPECT_EQ(e.t_junction, at(ij, 4, 2));
      EXPECT_EQ(e.from, 0.0);
      EXPECT_EQ(e.to, 2.0);
    }
  }
  EXPECT_TRUE(check_analysis_suitable(ts).suitable);
}

TEST(AnalysisSuitable, CrossingExtensionsAreReported) {
  // On a 7 x 7 clamped grid (knots 0,0,1,...,5,5): the s-line at index 4 (s = 3) stops at t-index
  // 3 (t = 2) going up, and the t-line at index 4 (t = 3) stops at s-index 3 (s = 2) going right.
  // Rays from either T-junction pass beside the other, cut-short line, so the first one's face
  // extension runs up to t = 5 (edge extension down to t = 1) and the second's right to s = 5
  // (back to s = 1): they cross at (s, t) = (3, 3).
  IndexLines L;
  L.s_knots = {0, 0, 1, 2, 3, 4, 5, 5};
  L.t_knots = L.s_knots;
  for (int i = 0; i < 8; ++i)
    L.s_lines.push_back(i == 4 ? IndexLines::Segment{4, 0, 3} : IndexLines::Segment{i, 0, 7});
  for (int j = 0; j < 8; ++j)
    L.t_lines.push_back(j == 4 ? IndexLines::Segment{4, 0, 3} : IndexLines::Segment{j, 0, 7});
  std::vector<std::array<int, 2>> ij;
  const TSpline ts = tspline_from_face_list(face_list_from_index_lines(L, &ij));
  ASSERT_TRUE(is_valid(validate(ts)));
  const AnalysisSuitability as = check_analysis_suitable(ts);
  EXPECT_FALSE(as.suitable);
  ASSERT_EQ(as.crossings.size(), 1u);
  EXPECT_EQ(as.crossings[0].first, at(ij, 3, 4));   // horizontal: the t-line's T-junction
  EXPECT_EQ(as.crossings[0].second, at(ij, 4, 3));  // vertical: the s-line's
}

}  // namespace
}  // namespace loftsman
