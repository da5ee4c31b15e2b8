// The physical indirect model's coefficients (scene/diffusion.h): marched through a homogeneous
// half-space they must give diffusion theory's closed-form fluence, and they stay finite and
// non-negative where diffusion itself fails.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/diffusion.h"

namespace vkvol {
namespace {

// The march of translucent_light_field.cpp in a homogeneous half-space, step by step, plus the
// boundary term, against K·(B·e^{−σ_tr z} − e^{−σz}) with K and B written out independently.
TEST(Diffusion, MarchedFluenceIsTheHalfSpaceSolution) {
  const double sigma = 8.0, g = 0.3, step = 1e-3;
  for (const double a : {0.9, 0.7, 0.5}) {
    const glm::dvec3 albedo(a);
    const double x = diffusion::transport_ratio(albedo, g).x;
    ASSERT_GT(x, diffusion::kMinTransportRatio) << "the floor would change the closed form";
    const double r = 3.0 * (1.0 - a * g);
    const double K = 3.0 * a * (1.0 + g - a * g) / (1.0 - x * x);
    const double B = (K * (r + 2.0) - 6.0 * a * g) / (K * (r + 2.0 * x));
    double marched = 0.0, direct = 1.0;
    for (int k = 1; k <= 1000; ++k) {
      marched = marched * std::exp(-sigma * x * step) +
                sigma * diffusion::source_gain(albedo, g).x * direct * diffusion::step_source(sigma, sigma * x, step);
      direct *= std::exp(-sigma * step);
      const double z = k * step;
      const double fluence = marched + diffusion::boundary_gain(albedo, g).x * direct;
      const double closed = diffusion::kFluenceGain * K * (B * std::exp(-sigma * x * z) - std::exp(-sigma * z));
      ASSERT_NEAR(fluence, closed, 1e-9 * std::abs(K)) << "albedo " << a << ", depth " << z;
    }
  }
}

// A conservative, isotropic half-space, where the floor on x is active: the gains must still be
// (1 − x)·K·B and K·(B − 1) from the definitions (the code's forms cancel 1 − x², these do not).
// Without the floor (x = 0) they would be 5 and 2: the classic 5·E0 deep inside, 2·E0 at the surface.
TEST(Diffusion, ConservativeHalfSpaceFollowsTheDefinitions) {
  const glm::dvec3 one(1.0);
  const double x = diffusion::transport_ratio(one, 0.0).x, r = 3.0;
  ASSERT_EQ(x, diffusion::kMinTransportRatio);
  const double K = 3.0 / (1.0 - x * x), B = K * (r + 2.0) / (K * (r + 2.0 * x));
  EXPECT_NEAR(diffusion::source_gain(one, 0.0).x, diffusion::kFluenceGain * (1.0 - x) * K * B, 1e-12);
  EXPECT_NEAR(diffusion::boundary_gain(one, 0.0).x, diffusion::kFluenceGain * K * (B - 1.0), 1e-12);
}

TEST(Diffusion, CoefficientsStayFiniteAndTheFluenceNonNegative) {
  for (double a = 0.0; a <= 1.0; a += 0.05)
    for (double g = -0.95; g <= 0.95; g += 0.05) {
      const glm::dvec3 albedo(a), x = diffusion::transport_ratio(albedo, g);
      const double s = diffusion::source_gain(albedo, g).x, b = diffusion::boundary_gain(albedo, g).x;
      ASSERT_TRUE(std::isfinite(s) && std::isfinite(b) && std::isfinite(x.x)) << a << " " << g;
      EXPECT_GE(s, 0.0) << a << " " << g;
      EXPECT_GE(x.x, diffusion::kMinTransportRatio);
      // The boundary term goes negative only for strong forward scattering (the sum is clamped).
      if (g <= 0.5) {
        EXPECT_GE(b, 0.0) << a << " " << g;
      }
    }
  EXPECT_EQ(diffusion::source_gain(glm::dvec3(0.0), 0.4).x, 0.0);
  EXPECT_NEAR(diffusion::step_source(2.0, 2.0, 0.1), 0.1 * std::exp(-0.2), 1e-12);  // σ = σ_tr
  EXPECT_NEAR(diffusion::step_source(3.0, 1.0, 0.2), (std::exp(-0.2) - std::exp(-0.6)) / 2.0, 1e-12);
}

TEST(Diffusion, PhysicalBlurFollowsTheDensestMaterial) {
  TransferTable table;
  table.entries = {glm::vec4(0.5f, 0.5f, 0.5f, 0.0f), glm::vec4(0.9f, 0.9f, 0.9f, 4.0f), glm::vec4(0.9f, 0.9f, 0.9f, 8.0f)};
  const double x = diffusion::transport_ratio(glm::dvec3(0.9), 0.0).x;
  EXPECT_NEAR(diffusion::blur_rate(table, 0.0), 1.0 / (8.0 * x), 1e-6);
  IndirectLight physical;
  physical.model = IndirectModel::Physical;
  const IndirectLight derived = effective_indirect(physical, table, 0.0);
  const double t = std::tan(glm::radians(0.5 * derived.blur_angle_deg));
  EXPECT_NEAR(derived.blur_reference_distance * t * t, 1.0 / (8.0 * x), 1e-6);
  IndirectLight kniss;
  kniss.blur_angle_deg = 12.0;
  EXPECT_EQ(effective_indirect(kniss, table, 0.0), kniss);
  EXPECT_NEAR(diffusion::escape_rate(table), diffusion::kEscapeRate * 8.0, 1e-12);
}

}  // namespace
}  // namespace vkvol
