#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "test_support.h"
#include "vkvol/transfer_function.h"

namespace vkvol {
namespace {

// 1 − (1 − a)^n computed without cancellation: −expm1(n·log1p(−a)).
double compose(double a, double n) { return -std::expm1(n * std::log1p(-a)); }

TEST(OpacityCorrection, TwoHalfStepsEqualOneFullStep) {
  // Bound: a few ulp; a(2 − a) is the cancellation-free form of 1 − (1 − a)².
  for (double e = -12.0; e <= -1e-3; e += 0.25) {
    for (double alpha : {std::pow(10.0, e), 1.0 - std::pow(10.0, e)}) {
      const double full = correct_opacity(alpha, 1.0, 1.0);
      const double half = correct_opacity(alpha, 1.0, 0.5);
      const double composed = half * (2.0 - half);
      EXPECT_NEAR(composed, full, 1e-15 * full) << "alpha = " << alpha;
      EXPECT_NEAR(full, alpha, 1e-15 * alpha) << "alpha = " << alpha;
    }
  }
}

TEST(OpacityCorrection, AlphaNearZero4096Slices) {
  const double alpha = 1e-7, ref = 2.0;
  const double a = correct_opacity(alpha, ref, ref / 4096.0);
  ASSERT_TRUE(std::isfinite(a));
  ASSERT_GT(a, 0.0);
  EXPECT_NEAR(compose(a, 4096.0), alpha, 1e-12 * alpha);
}

TEST(OpacityCorrection, AlphaNearOne4096Slices) {
  const double alpha = 1.0 - 1e-7, ref = 0.5;
  const double a = correct_opacity(alpha, ref, ref / 4096.0);
  ASSERT_TRUE(std::isfinite(a));
  ASSERT_GT(a, 0.0);
  EXPECT_NEAR(compose(a, 4096.0), alpha, 1e-12 * alpha);
  // The transmittance 1e-7 itself is recovered too, which is the harder quantity.
  const double transmittance = 1.0 - alpha;  // exact (Sterbenz)
  EXPECT_NEAR(std::exp(4096.0 * std::log1p(-a)), transmittance, 1e-10 * transmittance);
}

TEST(OpacityCorrection, EndpointsAndExtinction) {
  EXPECT_EQ(correct_opacity(0.0, 1.0, 0.3), 0.0);
  EXPECT_EQ(extinction_from_alpha(0.0, 1.0), 0.0);
  EXPECT_EQ(correct_opacity(0.4, 1.0, 0.0), 0.0);
  const double sigma = extinction_from_alpha(1.0, 0.5);
  EXPECT_TRUE(std::isfinite(sigma));
  EXPECT_DOUBLE_EQ(sigma, kMaxOpticalDepth / 0.5);
  EXPECT_GT(correct_opacity(1.0, 1.0, 1.0), 1.0 - 1e-15);
  EXPECT_LE(correct_opacity(1.0, 1.0, 1.0), 1.0);
  // Out-of-range alpha clamps.
  EXPECT_EQ(extinction_from_alpha(-0.5, 1.0), 0.0);
  EXPECT_EQ(extinction_from_alpha(2.0, 1.0), extinction_from_alpha(1.0, 1.0));
  // σ round-trips through alpha_from_extinction.
  const double s = extinction_from_alpha(0.3, 2.0);
  EXPECT_NEAR(alpha_from_extinction(s, 2.0), 0.3, 1e-15);
  EXPECT_NEAR(alpha_from_extinction(s, 1.0), correct_opacity(0.3, 2.0, 1.0), 1e-16);
}

TransferFunction three_points() {
  TransferFunction tf;
  tf.reference_length = 2.0;
  tf.points = {{10.0, {0.0, 0.0, 0.0}, 0.0}, {15.0, {1.0, 0.5, 0.0}, 0.5}, {20.0, {0.0, 1.0, 1.0}, 0.25}};
  return tf;
}

TEST(TransferTable, ExactAtControlPointsAndClampsBeyond) {
  const TransferFunction tf = three_points();
  ASSERT_TRUE(tf.validate().ok());
  const TransferTable table = tf.bake(0.0, 100.0, 11);  // data space: domain = [10, 20]
  EXPECT_EQ(table.domain_min, 10.0);
  EXPECT_EQ(table.domain_max, 20.0);
  ASSERT_EQ(table.entries.size(), 11u);
  for (const ControlPoint& p : tf.points) {
    const glm::dvec4 e = table.lookup(p.value);
    EXPECT_FLOAT_EQ(static_cast<float>(e.r), static_cast<float>(p.color.r)) << p.value;
    EXPECT_FLOAT_EQ(static_cast<float>(e.g), static_cast<float>(p.color.g)) << p.value;
    EXPECT_FLOAT_EQ(static_cast<float>(e.b), static_cast<float>(p.color.b)) << p.value;
    EXPECT_FLOAT_EQ(static_cast<float>(e.a), static_cast<float>(extinction_from_alpha(p.alpha, 2.0)));
  }
  // Halfway between entries 5 and 6 (values 15 and 16): the linear mix of both.
  const glm::dvec4 mid = table.lookup(15.5);
  const glm::dvec4 e5(table.entries[5]), e6(table.entries[6]);
  EXPECT_NEAR(mid.g, 0.5 * (e5.g + e6.g), 1e-12);
  // Clamp-to-edge beyond the domain.
  EXPECT_EQ(table.lookup(-1e9), glm::dvec4(table.entries.front()));
  EXPECT_EQ(table.lookup(1e9), glm::dvec4(table.entries.back()));
}

TEST(TransferTable, StepAndNormalizedAndEmpty) {
  TransferFunction step;
  step.points = {{0.0, {1.0, 0.0, 0.0}, 0.0}, {0.5, {1.0, 0.0, 0.0}, 0.0}, {0.5, {0.0, 0.0, 1.0}, 1.0},
                 {1.0, {0.0, 0.0, 1.0}, 1.0}};
  ASSERT_TRUE(step.validate().ok());
  const TransferTable t = step.bake(0.0, 1.0, 5);
  EXPECT_FLOAT_EQ(t.entries[1].r, 1.0f);
  EXPECT_FLOAT_EQ(t.entries[2].b, 1.0f);  // the step's upper side at the step value
  EXPECT_FLOAT_EQ(t.entries[3].a, static_cast<float>(kMaxOpticalDepth));

  TransferFunction norm;
  norm.normalized = true;
  norm.points = {{0.0, {0.0, 0.0, 0.0}, 0.0}, {1.0, {1.0, 1.0, 1.0}, 0.5}};
  const TransferTable n = norm.bake(100.0, 300.0, 3);
  EXPECT_EQ(n.domain_min, 100.0);
  EXPECT_EQ(n.domain_max, 300.0);
  EXPECT_NEAR(n.lookup(200.0).r, 0.5, 1e-7);
  EXPECT_NEAR(n.lookup(300.0).a, extinction_from_alpha(0.5, 1.0), 1e-6);

  // Constant data: the domain is widened and the table stays finite.
  const TransferTable c = norm.bake(7.0, 7.0, 16);
  EXPECT_LT(c.domain_min, 7.0);
  EXPECT_GT(c.domain_max, 7.0);
  EXPECT_TRUE(std::isfinite(c.lookup(7.0).r));

  const TransferTable empty = TransferFunction{}.bake(0.0, 1.0, 8);
  for (const glm::vec4& e : empty.entries) EXPECT_EQ(e.a, 0.0f);
}

TEST(TransferFunction, ValidateNamesThePoint) {
  TransferFunction tf = three_points();
  tf.points[2].value = 12.0;
  auto r = tf.validate();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("points[2]"), std::string::npos) << r.error().message;

  tf = three_points();
  tf.points[1].alpha = 1.5;
  r = tf.validate();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("points[1].alpha"), std::string::npos) << r.error().message;

  tf = three_points();
  tf.points[0].color.g = -0.1;
  EXPECT_FALSE(tf.validate().ok());
  tf = three_points();
  tf.points[0].value = NAN;
  EXPECT_FALSE(tf.validate().ok());
  tf = three_points();
  tf.reference_length = 0.0;
  EXPECT_FALSE(tf.validate().ok());
}

TEST(TransferFunctionJson, ParsesEveryKey) {
  auto tf = TransferFunction::from_json(R"({"reference_length": 0.5, "value_space": "normalized",
      "points": [{"value": 0, "color": [0, 0.5, 1], "alpha": 0}, {"value": 1, "alpha": 0.75}]})",
                                        "tf.json");
  ASSERT_TRUE(tf.ok()) << tf.error().message;
  EXPECT_EQ(tf->reference_length, 0.5);
  EXPECT_TRUE(tf->normalized);
  ASSERT_EQ(tf->points.size(), 2u);
  EXPECT_EQ(tf->points[0].color, glm::dvec3(0.0, 0.5, 1.0));
  EXPECT_EQ(tf->points[1].color, glm::dvec3(1.0));  // default white
  EXPECT_EQ(tf->points[1].alpha, 0.75);

  auto defaults = TransferFunction::from_json(R"({"points": []})", "tf.json");
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->reference_length, 1.0);
  EXPECT_FALSE(defaults->normalized);
}

TEST(TransferFunctionJson, IndirectModel) {
  auto physical = TransferFunction::from_json(R"({"points": [], "indirect": {"model": "physical"}})", "tf.json");
  ASSERT_TRUE(physical.ok()) << physical.error().message;
  EXPECT_EQ(physical->indirect.model, IndirectModel::Physical);
  auto kniss = TransferFunction::from_json(R"({"points": [], "indirect": {"model": "kniss", "blur_angle_deg": 20}})",
                                           "tf.json");
  ASSERT_TRUE(kniss.ok()) << kniss.error().message;
  EXPECT_EQ(kniss->indirect.model, IndirectModel::Kniss);
  EXPECT_EQ(kniss->indirect.blur_angle_deg, 20.0);
}

void expect_json_error(const char* text, ErrorCode code, const std::string& needle) {
  auto tf = TransferFunction::from_json(text, "my_tf.json");
  ASSERT_FALSE(tf.ok()) << text;
  EXPECT_EQ(tf.error().code, code) << tf.error().message;
  EXPECT_NE(tf.error().message.find("my_tf.json"), std::string::npos) << tf.error().message;
  EXPECT_NE(tf.error().message.find(needle), std::string::npos) << tf.error().message;
}

TEST(TransferFunctionJson, ErrorsNameTheKeyAndFile) {
  expect_json_error("{", ErrorCode::Parse, "invalid JSON");
  expect_json_error("[]", ErrorCode::Parse, "object");
  expect_json_error(R"({"points": [], "colour": 1})", ErrorCode::Parse, "unknown key 'colour'");
  expect_json_error(R"({"points": [{"value": 0}, {"value": 1, "alfa": 1}]})", ErrorCode::Parse,
                    "points[1].alfa");
  expect_json_error(R"({"points": [], "indirect": {"model": "diffusion"}})", ErrorCode::InvalidArgument,
                    "indirect.model");
  // The physical model derives its blur: a hand-set one is a contradiction, not silently ignored.
  expect_json_error(R"({"points": [], "indirect": {"model": "physical", "blur_angle_deg": 30}})",
                    ErrorCode::InvalidArgument, "derived from the medium");
  expect_json_error(R"({"points": [{"value": 0}, {"value": 1}, {"value": 2, "alpha": 1.5}]})",
                    ErrorCode::InvalidArgument, "points[2].alpha");
  expect_json_error(R"({"points": [{"value": 0, "alpha": "high"}]})", ErrorCode::Parse, "points[0].alpha");
  expect_json_error(R"({"points": [{"value": 0, "color": [1, 1]}]})", ErrorCode::Parse, "points[0].color");
  expect_json_error(R"({"points": [{"value": 0, "color": [1, 2, 0]}]})", ErrorCode::InvalidArgument,
                    "points[0].color[1]");
  expect_json_error(R"({"points": [{"alpha": 0}]})", ErrorCode::Parse, "points[0].value");
  expect_json_error(R"({"points": [{"value": 2}, {"value": 1}]})", ErrorCode::InvalidArgument,
                    "points[1].value");
  expect_json_error(R"({"points": [], "reference_length": -1})", ErrorCode::InvalidArgument,
                    "reference_length");
  expect_json_error(R"({"points": [], "value_space": "log"})", ErrorCode::InvalidArgument, "value_space");
  expect_json_error(R"({"reference_length": 1})", ErrorCode::Parse, "points");
}

TEST(TransferFunctionJson, LoadReadsAFileAndReportsMissingOnes) {
  test::TempDir dir;
  const std::string path = dir.file("tf.json");
  std::ofstream(path) << R"({"points": [{"value": 3, "alpha": 0.5}]})";
  auto tf = TransferFunction::load(path);
  ASSERT_TRUE(tf.ok()) << tf.error().message;
  EXPECT_EQ(tf->points[0].value, 3.0);

  auto missing = TransferFunction::load(dir.file("nope.json"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  EXPECT_NE(missing.error().message.find("nope.json"), std::string::npos);
}

}  // namespace
}  // namespace vkvol

namespace vkvol {
namespace {

// What the viewer saves reads back as the same function, every number to the last bit.
TEST(TransferFunctionJson, WritesWhatItReadsBack) {
  TransferFunction tf;
  tf.reference_length = 1.0 / 3.0;
  tf.points = {{0.1 + 0.2, {1.0 / 7.0, 0.5, 1.0}, 0.0, std::nullopt},
               {0.5, {0.25, 2.0 / 3.0, 0.0}, 1e-9, glm::dvec3(0.9, 0.6, 1.0 / 9.0)},
               {1.0 + 1e-15, {1.0, 1.0, 1.0}, 1.0, std::nullopt}};
  tf.surface = {0.7, 0.125, 3.5, 0.4, 12.0};
  tf.indirect = {IndirectModel::Kniss, 33.3, 0.07, BlurRule::PerSlice};
  auto back = TransferFunction::from_json(tf.to_json(), "saved.json");
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << tf.to_json();
  EXPECT_EQ(*back, tf);

  tf.normalized = true;
  tf.indirect = IndirectLight{};
  tf.indirect.model = IndirectModel::Physical;
  back = TransferFunction::from_json(tf.to_json(), "saved.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, tf);
}

}  // namespace
}  // namespace vkvol
