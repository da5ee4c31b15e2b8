// Regression tests for robustness bugs found by fuzzing and the hard-case suite. CPU only.
#include <gtest/gtest.h>

#include <string>

#include "io/nrrd_header.h"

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

}  // namespace
}  // namespace vkvol::stability
