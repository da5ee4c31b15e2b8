// Pre-integrated classification on the GPU: the same image as classification where the transfer
// function is constant, fewer slices for the same error where it is sharp, and finite on extremes.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/reference.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

using test::GpuTest;

// A thin band of the Marschner–Lobb signal's values, nearly opaque: an iso-surface that point
// samples a slice apart step over.
TransferFunction band_tf() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.02;
  tf.points = {{0.0, {1.0, 1.0, 1.0}, 0.0},
               {0.40, {1.0, 0.9, 0.8}, 0.0},
               {0.42, {1.0, 0.9, 0.8}, 0.9},
               {0.44, {1.0, 0.9, 0.8}, 0.0},
               {1.0, {1.0, 1.0, 1.0}, 0.0}};
  return tf;
}

class Preintegration : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    volume_ = make_demo_volume("demo:marschner-lobb?n=48").value();
    ASSERT_TRUE(engine().set_volume(volume_).ok());
    camera_ = Camera::fit(volume_.bounds(), {-0.3, -0.5, -1.0}, Projection::Perspective, 1.0, 30.0);
    light_.direction = glm::normalize(glm::dvec3(0.5, -0.7, -0.4));
    light_.intensity = 6.0;
    settings_.width = settings_.height = 64;
    settings_.precision = Precision::Float32;
  }
  Image render(Technique technique, int slices, vkvol::Preintegration mode, const TransferFunction& tf) {
    RenderSettings s = settings_;
    s.technique = technique;
    s.slices = slices;
    s.preintegration = mode;
    auto image = engine().render(tf, camera_, std::span<const Light>(&light_, 1), s);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image(s.width, s.height);
  }
  static double error(const Image& a, const Image& b) { return compare_images(a, b).relative_rmse; }

  Volume volume_;
  Camera camera_;
  Light light_;
  RenderSettings settings_;
};

TEST_F(Preintegration, AConstantTransferFunctionGivesTheClassifiedImage) {
  TransferFunction flat;
  flat.reference_length = 0.05;
  flat.points = {{0.0, {0.8, 0.5, 0.3}, 0.2}, {1.0, {0.8, 0.5, 0.3}, 0.2}};
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle}) {
    const Image classified = render(t, 96, vkvol::Preintegration::Off, flat);
    const Image integrated = render(t, 96, vkvol::Preintegration::On, flat);
    EXPECT_LT(error(integrated, classified), 2e-6) << to_string(t);
  }
}

// View-aligned against the CPU reference at a step fine enough for the band: pre-integration
// reaches classification's error at half the slices (measured: 3.6 % at 128 against 4.7 % at 256
// on the 64³ version of this scene).
TEST_F(Preintegration, ViewAlignedReachesTheClassifiedErrorWithHalfTheSlices) {
  const TransferFunction tf = band_tf();
  RenderSettings s = settings_;
  ReferenceOptions fine;
  fine.step_world = 0.001;
  const Image truth = render_reference(volume_, tf, camera_, s, fine).value();
  const double classified_64 = error(render(Technique::ViewAligned, 64, vkvol::Preintegration::Off, tf), truth);
  const double classified_256 = error(render(Technique::ViewAligned, 256, vkvol::Preintegration::Off, tf), truth);
  const double integrated_64 = error(render(Technique::ViewAligned, 64, vkvol::Preintegration::On, tf), truth);
  const double integrated_128 = error(render(Technique::ViewAligned, 128, vkvol::Preintegration::On, tf), truth);
  EXPECT_LT(integrated_128, classified_256);
  EXPECT_LT(integrated_64, 0.5 * classified_64);
  std::printf("view-aligned band: classified 64 %.4f, 256 %.4f; pre-integrated 64 %.4f, 128 %.4f\n", classified_64,
              classified_256, integrated_64, integrated_128);
}

// Half-angle against its own converged image (4096 classified slices, a light buffer finer than
// the voxels): pre-integration lowers the error at every slice count tried.
TEST_F(Preintegration, HalfAngleLowersTheErrorAtEqualSlices) {
  const TransferFunction tf = band_tf();
  settings_.light_buffer_width = settings_.light_buffer_height = 192;
  const Image truth = render(Technique::HalfAngle, 4096, vkvol::Preintegration::Off, tf);
  for (int slices : {64, 128, 256}) {
    const double classified = error(render(Technique::HalfAngle, slices, vkvol::Preintegration::Off, tf), truth);
    const double integrated = error(render(Technique::HalfAngle, slices, vkvol::Preintegration::On, tf), truth);
    EXPECT_LT(integrated, classified) << slices;
    std::printf("half-angle band, %d slices: classified %.4f, pre-integrated %.4f\n", slices, classified, integrated);
  }
}

TEST_F(Preintegration, ExtremeOpacitiesAndClippingStayFinite) {
  TransferFunction opaque = band_tf();
  opaque.reference_length = 1e-6;  // σ at the clamp of extinction_from_alpha
  TransferFunction empty = band_tf();
  for (ControlPoint& p : empty.points) p.alpha = 0.0;
  settings_.clip_planes = {{glm::dvec3(0.3, -1.0, 0.2), 0.45}};
  for (Technique t : {Technique::ViewAligned, Technique::HalfAngle})
    for (const TransferFunction* tf : {&opaque, &empty})
      for (int slices : {2, 97, 2048}) {
        const Image image = render(t, slices, vkvol::Preintegration::On, *tf);
        EXPECT_TRUE(image.all_finite()) << to_string(t) << " " << slices;
      }
}

}  // namespace
}  // namespace vkvol
