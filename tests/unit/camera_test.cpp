#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vkvol/camera.h"

namespace vkvol {
namespace {

glm::dvec3 project(const glm::dmat4& view_proj, glm::dvec3 p) {
  const glm::dvec4 c = view_proj * glm::dvec4(p, 1.0);
  return glm::dvec3(c) / c.w;
}

glm::dvec3 corner(const Box& box, int c) { return box.corner(c); }

const Box kBox{{-1.0, 0.0, 2.0}, {2.0, 1.5, 2.5}};

TEST(Camera, TargetProjectsToCentreAndUpIsUp) {
  for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    Camera cam;
    cam.projection = proj;
    cam.position = {1.0, 2.0, 5.0};
    cam.target = {0.5, 0.75, 2.25};
    cam.up = {0.0, 1.0, 0.0};
    const CameraMatrices m = camera_matrices(cam, kBox, 1.5);
    const glm::dvec3 c = project(m.view_proj, cam.target);
    EXPECT_NEAR(c.x, 0.0, 1e-12);
    EXPECT_NEAR(c.y, 0.0, 1e-12);
    EXPECT_GT(c.z, 0.0);
    EXPECT_LT(c.z, 1.0);
    // +up lands in the upper half (Vulkan ndc y < 0 is the top row); right is +x.
    const glm::dvec3 right = glm::normalize(glm::cross(cam.view_dir(), cam.up));
    const glm::dvec3 up_in_plane = glm::normalize(glm::cross(right, cam.view_dir()));
    EXPECT_LT(project(m.view_proj, cam.target + 0.1 * up_in_plane).y, -1e-3);
    EXPECT_GT(project(m.view_proj, cam.target + 0.1 * right).x, 1e-3);
    // Nearer points have smaller depth: depth runs 0 (near) to 1 (far).
    EXPECT_LT(project(m.view_proj, cam.target - 0.2 * cam.view_dir()).z, c.z);
  }
}

TEST(Camera, InverseRoundTrip) {
  Camera cam;
  cam.position = {3.0, -1.0, 7.0};
  cam.target = kBox.center();
  for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    cam.projection = proj;
    const CameraMatrices m = camera_matrices(cam, kBox, 0.75);
    const glm::dmat4 id = m.inv_view_proj * m.view_proj;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(id[c][r], c == r ? 1.0 : 0.0, 1e-12);
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 p = corner(kBox, k);
      const glm::dvec4 q = m.inv_view_proj * glm::dvec4(project(m.view_proj, p), 1.0);
      EXPECT_NEAR(glm::length(glm::dvec3(q) / q.w - p), 0.0, 1e-10);
    }
  }
}

TEST(Camera, PerspectiveFlipsOnlyY) {
  Camera cam;
  const glm::dmat4 p = cam.projection_matrix(2.0, 0.5, 10.0);
  const double f = 1.0 / std::tan(0.5 * cam.fov_y_deg * 3.14159265358979323846 / 180.0);
  EXPECT_NEAR(p[0][0], f / 2.0, 1e-14);
  EXPECT_NEAR(p[1][1], -f, 1e-14);
  // Depth 0 at near and 1 at far (GLM_FORCE_DEPTH_ZERO_TO_ONE).
  const glm::dvec4 n = p * glm::dvec4(0, 0, -0.5, 1), fa = p * glm::dvec4(0, 0, -10.0, 1);
  EXPECT_NEAR(n.z / n.w, 0.0, 1e-14);
  EXPECT_NEAR(fa.z / fa.w, 1.0, 1e-14);
}

TEST(Camera, FitFramesAllCorners) {
  const glm::dvec3 dirs[] = {{0, 0, -1}, {-0.4, -0.5, -1.0}, {1, 0, 0}, {0.3, 0.9, -0.2},
                             {0, -1, 0}, {0, 1, 0},          {1, 1, 1}, {0.001, -1, 0.002}};
  const Box cube{{-1, -1, -1}, {1, 1, 1}};
  for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    for (double aspect : {1.0, 16.0 / 9.0, 0.5, 3.0}) {
      for (const glm::dvec3& dir : dirs) {
        for (const Box* b : {&kBox, &cube}) {
          const Box& box = *b;
          const Camera cam = Camera::fit(box, dir, proj, aspect);
          EXPECT_NEAR(glm::length(cam.view_dir() - glm::normalize(dir)), 0.0, 1e-12);
          const CameraMatrices m = camera_matrices(cam, box, aspect);
          double extent = 0.0;
          for (int k = 0; k < 8; ++k) {
            const glm::dvec3 c = project(m.view_proj, corner(box, k));
            EXPECT_LE(std::abs(c.x), 1.0);
            EXPECT_LE(std::abs(c.y), 1.0);
            EXPECT_GT(c.z, 0.0);
            EXPECT_LT(c.z, 1.0);
            extent = std::max({extent, std::abs(c.x), std::abs(c.y)});
          }
          // Not wastefully small either: a cube's corners lie on the fitted sphere, so one of
          // them reaches at least half the frame along the tighter axis.
          if (b == &cube) {
            EXPECT_GT(extent, 0.5) << "aspect " << aspect;
          }
        }
      }
    }
  }
}

TEST(Camera, FitLookingStraightDownPicksAnotherUp) {
  const Camera down = Camera::fit(kBox, {0, -1, 0}, Projection::Perspective, 1.0);
  EXPECT_GT(glm::length(glm::cross(down.view_dir(), down.up)), 0.99);
  const Camera almost = Camera::fit(kBox, {0.01, -1, 0}, Projection::Perspective, 1.0);  // 0.57°
  EXPECT_GT(glm::length(glm::cross(almost.view_dir(), almost.up)), 0.99);
  // Tilted 5° from vertical: world y stays up.
  const Camera tilted =
      Camera::fit(kBox, {0.0, -1, std::tan(0.0873)}, Projection::Perspective, 1.0);
  EXPECT_EQ(tilted.up, glm::dvec3(0, 1, 0));
}

TEST(Camera, ClipRangeEyeInsideBox) {
  Camera cam;
  cam.position = kBox.center();
  cam.target = kBox.center() + glm::dvec3(0.3, 0.1, -1.0);
  const ClipRange clip = clip_range(cam, kBox);
  EXPECT_NEAR(clip.near_plane, 1e-3 * kBox.diagonal(), 1e-15);
  EXPECT_GT(clip.far_plane, clip.near_plane);
  for (int k = 0; k < 8; ++k)  // the farthest corner is still in range
    EXPECT_LT(glm::dot(corner(kBox, k) - cam.position, cam.view_dir()), clip.far_plane);
}

TEST(Camera, ClipRangeKeepsWholeBoxInFront) {
  Camera cam;
  cam.position = {0.5, 0.75, 9.0};
  cam.target = kBox.center();
  const ClipRange clip = clip_range(cam, kBox);
  for (int k = 0; k < 8; ++k) {
    const double z = glm::dot(corner(kBox, k) - cam.position, cam.view_dir());
    EXPECT_GT(z, clip.near_plane);
    EXPECT_LT(z, clip.far_plane);
  }
  EXPECT_GT(clip.near_plane, 0.9 * 6.5);  // tight: the nearest corner is about 6.5 away
  // The camera's own planes win.
  cam.near_plane = 0.25;
  cam.far_plane = 40.0;
  const ClipRange own = clip_range(cam, kBox);
  EXPECT_EQ(own.near_plane, 0.25);
  EXPECT_EQ(own.far_plane, 40.0);
}

TEST(Camera, NearPlaneKeepsObliqueFace) {
  // Eye just outside a large face, looking at it obliquely: corners of that face lie behind the
  // eye's plane, yet the face is in view close to the eye. No visible surface point may fall
  // before the near plane (ndc depth < 0).
  const Box big{{-50.0, -50.0, 0.0}, {50.0, 50.0, 1.0}};
  Camera cam;
  cam.position = {0.0, 0.0, 1.2};
  cam.target = {0.0, 5.0, 0.0};
  cam.fov_y_deg = 60.0;
  const double aspect = 1.6;
  const CameraMatrices m = camera_matrices(cam, big, aspect);
  ASSERT_GT(m.clip.near_plane, 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  int visible = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 p(u(rng) * 0.2, u(rng) * 0.2, 1.0);  // the top face near the eye
    const glm::dvec4 c = m.view_proj * glm::dvec4(p, 1.0);
    if (c.w <= 0.0) continue;
    const glm::dvec3 ndc = glm::dvec3(c) / c.w;
    if (std::abs(ndc.x) > 1.0 || std::abs(ndc.y) > 1.0) continue;
    ++visible;
    EXPECT_GE(ndc.z, 0.0) << "clipped by near at " << p.x << "," << p.y;
    EXPECT_LE(ndc.z, 1.0);
  }
  EXPECT_GT(visible, 1000);
}

TEST(Camera, OrthographicClipStartsAtBox) {
  const Camera cam = Camera::fit(kBox, {0.2, -0.3, -1.0}, Projection::Orthographic, 1.0);
  const ClipRange clip = clip_range(cam, kBox);
  EXPECT_GE(clip.near_plane, 0.0);
  EXPECT_LT(clip.near_plane, clip.far_plane);
  for (int k = 0; k < 8; ++k) {
    const double z = glm::dot(corner(kBox, k) - cam.position, cam.view_dir());
    EXPECT_GT(z, clip.near_plane);
    EXPECT_LT(z, clip.far_plane);
  }
}

TEST(Camera, BoxBehindEyeStillGivesValidRange) {
  Camera cam;
  cam.position = {0.0, 0.0, 10.0};
  cam.target = {0.0, 0.0, 20.0};  // the box is behind
  for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    cam.projection = proj;
    const CameraMatrices m = camera_matrices(cam, kBox, 1.0);
    EXPECT_GE(m.clip.near_plane, 0.0);
    EXPECT_LT(m.clip.near_plane, m.clip.far_plane);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(m.inv_view_proj[c][r]));
  }
}

}  // namespace
}  // namespace vkvol
