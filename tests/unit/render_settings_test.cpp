#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vkvol/render_settings.h"

namespace vkvol {
namespace {

TEST(RenderSettings, TechniqueAndPrecisionRoundTrip) {
  for (Technique t : {Technique::ViewAligned}) {
    auto parsed = parse_technique(to_string(t));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, t);
  }
  for (Precision p : {Precision::Unorm8, Precision::Float16, Precision::Float32}) {
    auto parsed = parse_precision(to_string(p));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, p);
  }
  EXPECT_STREQ(to_string(Precision::Float16), "16f");
  EXPECT_STREQ(to_string(Technique::ViewAligned), "view-aligned");
}

TEST(RenderSettings, RejectsUnknownNames) {
  auto t = parse_technique("half-angle-ish");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(t.error().message.find("half-angle-ish"), std::string::npos);
  EXPECT_FALSE(parse_technique("").ok());
  EXPECT_FALSE(parse_precision("16").ok());
  EXPECT_FALSE(parse_precision("32F").ok());
}

void expect_invalid(const RenderSettings& s, const std::string& field) {
  auto r = s.validate();
  ASSERT_FALSE(r.ok()) << field;
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
}

TEST(RenderSettings, ValidateChecksEveryField) {
  RenderSettings ok;
  EXPECT_TRUE(ok.validate().ok());
  ok.precision = Precision::Unorm8;
  ok.width = RenderSettings::kMaxImageSize;
  ok.slices = RenderSettings::kMaxSlices;
  ok.background = {2.0, 0.0, 0.0, 0.0};  // HDR colour is fine
  EXPECT_TRUE(ok.validate().ok());

  RenderSettings s;
  s.width = 0;
  expect_invalid(s, "width");
  s = {};
  s.height = RenderSettings::kMaxImageSize + 1;
  expect_invalid(s, "height");
  s = {};
  s.slices = 0;
  expect_invalid(s, "slices");
  s.slices = RenderSettings::kMaxSlices + 1;
  expect_invalid(s, "slices");
  s = {};
  s.sample_distance_world = -0.1;
  expect_invalid(s, "sample_distance");
  s.sample_distance_world = INFINITY;
  expect_invalid(s, "sample_distance");
  s = {};
  s.background.a = 1.5;
  expect_invalid(s, "background.a");
  s = {};
  s.background.g = -0.5;
  expect_invalid(s, "background.g");
  s = {};
  s.background.r = NAN;
  expect_invalid(s, "background.r");
}

}  // namespace
}  // namespace vkvol
