// Regression tests for robustness bugs found by fuzzing and the hard-case suite. CPU only.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/nrrd_header.h"
#include "slicing/data_bounds.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume_view.h"

namespace vkvol::stability {
namespace {

// Found by fuzz_nrrd_header: a 'dimension: 4' after a three-entry 'sizes' line left `sizes`
// shorter than the dimension, and the parser read past its end. Now a clear Parse error: a field
// may appear only once.
TEST(StabilityRegression, NrrdDimensionRepeatedAfterSizes) {
  const std::string text =
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndimension: 4\n\n\x07";
  auto header = io::parse_nrrd_header(text, "bad.nrrd");
  ASSERT_FALSE(header.ok());
  EXPECT_EQ(header.error().code, ErrorCode::Parse);
  EXPECT_NE(header.error().message.find("field 'dimension' appears twice"), std::string::npos) << header.error().message;
  const std::string spacings =
      "NRRD0004\ntype: uchar\ndimension: 3\nspacings: 1 1 1\nencoding: raw\ndimension: 4\n"
      "sizes: 1 1 1 1\n\n\x07";
  auto h2 = io::parse_nrrd_header(spacings, "bad.nrrd");
  ASSERT_FALSE(h2.ok());
  EXPECT_NE(h2.error().message.find("field 'dimension' appears twice"), std::string::npos) << h2.error().message;
}

// Found by fuzz_api: a float64 volume spanning ±1e308 gave a table domain whose width overflowed,
// so to_unit() was NaN and the tight-bounds scan turned it into an index far outside its table
// (SIGSEGV). Now doubles read as at most ±FLT_MAX (what the texture holds) and a coordinate the
// table cannot place keeps its brick.
TEST(StabilityRegression, HugeFloat64RangeKeepsTheTightBoundsScanInside) {
  const std::vector<double> values{-1e308, 0.0, 1e308, 5.0, -2.0, 1e300, 7.0, -1e307};
  VolumeView view;
  view.data = values.data();
  view.type = ElementType::Float64;
  view.dims = {2, 2, 2};
  const VoxelRows rows(view);
  EXPECT_EQ(rows.range().max, double(std::numeric_limits<float>::max()));
  TransferTable table;
  table.domain_min = -std::numeric_limits<double>::max();
  table.domain_max = std::numeric_limits<double>::max();  // its width overflows to infinity
  table.entries.assign(256, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f));
  // What the scan saw before: a brick maximum that became +inf in float, placed at inf/inf.
  const float inf = std::numeric_limits<float>::infinity();
  ASSERT_TRUE(std::isnan(table.to_unit(double(inf))));
  slicing::BrickRanges bricks = slicing::compute_brick_ranges(rows);
  bricks.max[0] = inf;
  const slicing::DataBounds bounds = slicing::tight_data_bounds(bricks, table);
  EXPECT_TRUE(bounds.has_data) << "an unplaceable range is kept, not dropped";
}

// Found by fuzz_api with it: a constant volume of a large value (1e20) baked a table of zero width
// (1e20 ± 0.5 is 1e20), so every lookup divided 0 by 0. The widening now scales with the value.
TEST(StabilityRegression, ConstantVolumeOfALargeValueBakesATableOfPositiveWidth) {
  TransferFunction tf;
  tf.normalized = true;
  tf.points = {{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 1.0}};
  for (double v : {1e20, -3e30, 4e9, 1e300}) {
    const TransferTable t = tf.bake(v, v);
    EXPECT_GT(t.domain_max, t.domain_min) << v;
    EXPECT_TRUE(std::isfinite(t.to_unit(v))) << v;
  }
}

}  // namespace
}  // namespace vkvol::stability
