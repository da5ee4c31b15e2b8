// Cameras users put in awkward places: inside the volume, on its surface, very close, very far,
// and with a near plane cutting through the slices.
#include <gtest/gtest.h>

#include "stability_support.h"

namespace vkvol::stability {
namespace {

struct CameraCase {
  const char* name;
  Camera camera;
  double bound;  // relative RMSE against the reference
};

void run_cases(StabilityTest& t, const Volume& volume, const std::vector<CameraCase>& cases, int slices = 512) {
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  for (const CameraCase& c : cases) {
    RenderSettings settings = small_settings(32, slices);
    const Image image = t.gpu(volume, tf, c.camera, settings);
    expect_sane(image, c.name);
    const Image ref = StabilityTest::reference(volume, tf, c.camera, settings, 0.002);
    expect_sane(ref, std::string(c.name) + " (reference)");
    const ImageError e = compare_images(image, ref);
    VKVOL_MEASURED("%s: relative RMSE %.3e, max |d alpha| %.2e (bound %.0e)\n", c.name, e.relative_rmse,
                   e.max_abs[3], c.bound);
    EXPECT_LT(e.relative_rmse, c.bound) << c.name;
  }
}

Camera look(glm::dvec3 position, glm::dvec3 target, Projection p = Projection::Perspective, double fov = 60.0) {
  Camera c;
  c.projection = p;
  c.position = position;
  c.target = target;
  c.fov_y_deg = fov;
  c.ortho_height = 1.0;
  return c;
}

// At the exact centre, looking along a diagonal; perspective and orthographic (half the volume
// is behind the eye and must be clipped, not mirrored).
TEST_F(StabilityTest, CameraInsideTheVolume) {
  const Volume volume = test::smooth_blobs(32);
  run_cases(*this, volume,
            {{"inside, centre, perspective", look({0, 0, 0}, {1, 1, 1}), 1e-2},
             {"inside, centre, orthographic", look({0, 0, 0}, {1, -1, 1}, Projection::Orthographic), 1e-2},
             {"inside, near a corner", look({0.9, 0.9, 0.9}, {0, 0, 0}, Projection::Perspective, 90.0), 1e-2}});
}

// The eye exactly on a face, on an edge and on a corner of the box.
TEST_F(StabilityTest, CameraOnTheBoxSurface) {
  const Volume volume = test::smooth_blobs(32);  // box [-1, 1]^3
  run_cases(*this, volume,
            {{"on a face", look({0, 0, 1}, {0, 0, 0}), 1e-2},
             {"on an edge", look({1, 1, 0}, {0, 0, 0}), 1e-2},
             {"on a corner", look({1, 1, 1}, {0, 0, 0}), 1e-2},
             {"on a face, looking out", look({0, 0, 1}, {0, 0, 2}), 1e-2}});
}

// Zoomed in to a few voxels (fov 0.05°, ortho height 1e-3 of the box) and out until the box is
// a dot (distance 1e4 box diagonals): finite, and matching the reference.
TEST_F(StabilityTest, ExtremeZoom) {
  const Volume volume = test::smooth_blobs(32);
  Camera in_persp = look({0.05, 0.1, 3.0}, {0.05, 0.1, 0.0}, Projection::Perspective, 0.05);
  Camera in_ortho = look({0.05, 0.1, 3.0}, {0.05, 0.1, 0.0}, Projection::Orthographic);
  in_ortho.ortho_height = 2e-3;
  Camera out = look({0.0, 0.0, 3.5e4}, {0, 0, 0}, Projection::Perspective, 30.0);
  run_cases(*this, volume,
            {{"zoom in, fov 0.05 deg", in_persp, 1e-2},
             {"zoom in, ortho height 2e-3", in_ortho, 1e-2}});
  // So far out the whole box covers a fraction of a pixel: the output is finite and almost
  // empty on both renderers (coverage compared absolutely: a relative error of a speck is noise).
  RenderSettings settings = small_settings(32, 256);
  const TransferFunction tf = test::ramp_tf(0.3, 0.05);
  const Image image = gpu(volume, tf, out, settings);
  expect_sane(image, "zoom out 1e4");
  const Image ref = reference(volume, tf, out, settings, 0.002);
  const ImageError e = compare_images(image, ref);
  VKVOL_MEASURED("zoom out to 3.5e4: max alpha GPU %.3e reference %.3e, max |d alpha| %.2e (bound 0.2)\n",
                 max_alpha(image), max_alpha(ref), e.max_abs[3]);
  EXPECT_LT(e.max_abs[3], 0.2);
}

// An explicit near plane halfway into the box: slices in front of it are cut, matching the
// reference, which starts its rays at the same plane.
TEST_F(StabilityTest, NearPlaneCuttingSlices) {
  const Volume volume = test::smooth_blobs(32);
  Camera persp = look({0, 0, 3}, {0, 0, 0}, Projection::Perspective, 45.0);
  persp.near_plane = 3.0;  // through the box centre
  Camera ortho = look({0.1, 0.2, 3}, {0, 0, 0}, Projection::Orthographic);
  ortho.ortho_height = 2.5;
  ortho.near_plane = 2.6;
  Camera both = persp;
  both.near_plane = 2.5;
  both.far_plane = 3.2;
  run_cases(*this, volume,
            {{"near through the centre, perspective", persp, 1e-2},
             {"near inside, orthographic", ortho, 1e-2},
             {"near and far inside", both, 1e-2}});
}

}  // namespace
}  // namespace vkvol::stability
