// The pre-integrated table against integrals computed independently, and the plan's choice.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/preintegrated_table.h"
#include "vkvol/transfer_function.h"

namespace vkvol {
namespace {

TransferTable band_table() {
  TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.02;
  tf.points = {{0.0, {1.0, 1.0, 1.0}, 0.0},
               {0.40, {1.0, 0.5, 0.2}, 0.0},
               {0.42, {0.2, 0.9, 0.6}, 0.9},
               {0.44, {1.0, 0.5, 0.2}, 0.0},
               {1.0, {0.3, 0.3, 0.3}, 0.2}};
  return tf.bake(0.0, 1.0, 256);
}

// ∫ from a to b (entry units) of the linearly interpolated σ and σ·c, by a fine midpoint sum.
glm::dvec4 brute_average(const TransferTable& t, double a, double b) {
  const int steps = 20000;
  glm::dvec4 sum(0.0);
  const double n = double(t.entries.size() - 1);
  for (int k = 0; k < steps; ++k) {
    const double x = a + (b - a) * (k + 0.5) / steps;
    const glm::dvec4 e = t.lookup(t.domain_min + x / n * (t.domain_max - t.domain_min));
    sum += glm::dvec4(glm::dvec3(e) * e.a, e.a);
  }
  return sum / double(steps);
}

TEST(PreintegratedTable, EntriesAreTheAveragesOfTheTable) {
  const TransferTable t = band_table();
  const PreintegratedTable p = preintegrate(t);
  ASSERT_EQ(p.size, 256);
  ASSERT_EQ(p.entries.size(), 256u * 256u);
  for (auto [i, j] : {std::pair{0, 255}, {100, 110}, {102, 109}, {105, 106}, {40, 200}, {107, 107}}) {
    const glm::vec4 e = p.entries[std::size_t(j) * 256 + std::size_t(i)];
    const glm::dvec4 want = i == j ? glm::dvec4(glm::dvec3(t.entries[std::size_t(i)]) * double(t.entries[std::size_t(i)].a),
                                                t.entries[std::size_t(i)].a)
                                   : brute_average(t, i, j);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(e[c], want[c], 1e-6 * std::max(1.0, std::abs(want[c]))) << i << " " << j << " " << c;
    // Symmetric: front and back may come either way round.
    EXPECT_EQ(e, p.entries[std::size_t(i) * 256 + std::size_t(j)]);
  }
}

TEST(PreintegratedTable, AConstantFunctionGivesItselfEverywhere) {
  TransferFunction tf;
  tf.points = {{0.0, {0.8, 0.4, 0.2}, 0.3}, {1.0, {0.8, 0.4, 0.2}, 0.3}};
  const TransferTable t = tf.bake(0.0, 1.0, 64);
  const PreintegratedTable p = preintegrate(t);
  const float sigma = t.entries[0].a;
  for (const glm::vec4& e : p.entries) {
    EXPECT_NEAR(e.a, sigma, 1e-6f * sigma);
    EXPECT_NEAR(e.r, 0.8f * sigma, 1e-6f * sigma);
  }
}

TEST(PreintegratedTable, HugeAndZeroExtinctionsStayFinite) {
  TransferFunction tf;
  tf.reference_length = 1e-6;
  tf.points = {{0.0, {1.0, 1.0, 1.0}, 0.0}, {0.5, {1.0, 1.0, 1.0}, 1.0}, {1.0, {1.0, 1.0, 1.0}, 0.0}};
  const PreintegratedTable p = preintegrate(tf.bake(0.0, 1.0));
  for (const glm::vec4& e : p.entries)
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(e[c]) && e[c] >= 0.0f);
  EXPECT_TRUE(preintegrate(TransferTable{}).entries.empty());
}

}  // namespace
}  // namespace vkvol
