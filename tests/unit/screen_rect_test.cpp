// Pixel rectangles: projected boxes and polygons, and the set operations translucency's pass
// rectangles are built from.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slicing/screen_rect.h"

namespace vkvol::slicing {
namespace {

// x, y in [−1, 1] map to a 100×50 image: pixel = (ndc · 0.5 + 0.5) · size.
const glm::dmat4 kIdentity(1.0);

TEST(ScreenRect, ProjectedPointsAreBoundedAndGrownByTheMargin) {
  const std::vector<glm::dvec3> triangle = {{-0.5, -0.5, 0.5}, {0.5, -0.5, 0.5}, {0.0, 0.5, 0.5}};
  EXPECT_EQ(project_points_rect(kIdentity, triangle, 100, 50, 0.0), (PixelRect{25, 12, 50, 26}));
  EXPECT_EQ(project_points_rect(kIdentity, triangle, 100, 50, 2.0), (PixelRect{23, 10, 54, 30}));
  EXPECT_EQ(project_points_rect(kIdentity, {}, 100, 50, 2.0), PixelRect{});
  // Clamped to the image; wholly outside it, empty.
  const std::vector<glm::dvec3> wide = {{-3.0, 0.0, 0.5}, {3.0, 0.2, 0.5}};
  EXPECT_EQ(project_points_rect(kIdentity, wide, 100, 50, 1.0), (PixelRect{0, 24, 100, 7}));
  const std::vector<glm::dvec3> outside = {{2.0, 2.0, 0.5}, {3.0, 3.0, 0.5}};
  EXPECT_EQ(project_points_rect(kIdentity, outside, 100, 50, 1.0), PixelRect{});
}

TEST(ScreenRect, PointBehindTheEyeCoversTheWholeImage) {
  glm::dmat4 m(1.0);
  m[3][3] = 0.0;  // w = −z: points at z > 0 lie behind the eye
  m[2][3] = -1.0;
  const std::vector<glm::dvec3> points = {{0.0, 0.0, -1.0}, {0.1, 0.0, 1.0}};
  EXPECT_EQ(project_points_rect(m, points, 100, 50, 0.0), (PixelRect{0, 0, 100, 50}));
}

TEST(ScreenRect, NaNMatrixGivesNoIndexFromIt) {
  glm::dmat4 m(std::nan(""));
  const std::vector<glm::dvec3> points = {{0.0, 0.0, 0.0}};
  const PixelRect r = project_points_rect(m, points, 100, 50, 1.0);
  EXPECT_GE(r.x, 0);
  EXPECT_LE(r.x + r.width, 100);
}

TEST(ScreenRect, UnionIntersectionAndGrowth) {
  const PixelRect a{10, 10, 20, 10}, b{25, 5, 10, 10}, empty{};
  EXPECT_EQ(bounding_union(a, b), (PixelRect{10, 5, 25, 15}));
  EXPECT_EQ(bounding_union(a, empty), a);
  EXPECT_EQ(bounding_union(empty, b), b);
  EXPECT_EQ(intersection(a, b), (PixelRect{25, 10, 5, 5}));
  EXPECT_EQ(intersection(a, PixelRect{40, 40, 5, 5}), PixelRect{});
  EXPECT_EQ(intersection(a, empty), PixelRect{});
  EXPECT_EQ(grown(a, 3), (PixelRect{7, 7, 26, 16}));
  EXPECT_EQ(grown(empty, 3), PixelRect{});
}

// The four rectangles around an inner one tile the outer exactly: every pixel of outer is in the
// inner one or in exactly one of them, and none lies outside outer.
TEST(ScreenRect, OutsideTilesWhatTheInnerLeaves) {
  const PixelRect outer{10, 20, 30, 25};
  const auto contains = [](const PixelRect& r, int x, int y) {
    return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
  };
  for (const PixelRect inner : {PixelRect{15, 25, 10, 5}, PixelRect{0, 0, 15, 100}, PixelRect{10, 20, 30, 25},
                                PixelRect{35, 40, 20, 20}, PixelRect{100, 100, 5, 5}, PixelRect{}}) {
    const std::array<PixelRect, 4> parts = outside(outer, inner);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        int count = contains(inner, x, y) && contains(outer, x, y) ? 1 : 0;
        for (const PixelRect& part : parts) count += contains(part, x, y) ? 1 : 0;
        EXPECT_EQ(count, contains(outer, x, y) ? 1 : 0) << x << " " << y << " inner " << inner.x << " " << inner.y;
      }
  }
}

}  // namespace
}  // namespace vkvol::slicing
