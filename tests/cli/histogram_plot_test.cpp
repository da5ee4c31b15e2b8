// `vkvol info --histogram`: the chart canvas draws what it is given, the plot shows the transfer
// function where its values lie, and the command writes SVG and PNG whole or refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "chart.h"
#include "histogram_plot.h"
#include "test_support.h"
#include "vkvol/volume.h"

namespace vkvol {
namespace {

namespace fs = std::filesystem;
using cli::Chart;
using cli::HistogramPlotLayout;

TEST(Chart, RasterDrawsRectanglesLinesAndText) {
  Chart chart(40, 30);
  chart.rect(2, 2, 10, 10, glm::dvec3(1, 0, 0));
  chart.line({{20, 5}, {38, 5}}, glm::dvec3(0, 0, 1), 2.0);
  chart.text(2, 28, "A1", glm::dvec3(0), 12);
  const Image image = chart.raster(1);
  ASSERT_EQ(image.width, 40);
  ASSERT_EQ(image.height, 30);
  EXPECT_NEAR(image.pixel(6, 6).r, 1.0f, 1e-6);
  EXPECT_NEAR(image.pixel(6, 6).g, 0.0f, 1e-6);
  EXPECT_NEAR(image.pixel(14, 6).g, 1.0f, 1e-6) << "white outside the rectangle";
  EXPECT_NEAR(image.pixel(30, 5).b, 1.0f, 1e-6);
  EXPECT_LT(image.pixel(30, 5).r, 0.01f);
  EXPECT_NEAR(image.pixel(30, 9).r, 1.0f, 1e-6) << "a 2-unit line is no wider than that";
  int ink = 0;
  for (int y = 18; y < 29; ++y)
    for (int x = 0; x < 20; ++x) ink += image.pixel(x, y).r < 0.5f;
  EXPECT_GT(ink, 20) << "the glyphs leave ink above the baseline";
  const std::string svg = chart.svg();
  for (const char* part : {"<rect x=\"2\"", "<polyline", "stroke=\"#0000ff\"", ">A1</text>"})
    EXPECT_NE(svg.find(part), std::string::npos) << part << " in\n" << svg;
}

// Values 0..1 spread evenly; the transfer function is blue and clear below 0.5, opaque red above.
TEST(HistogramPlot, ShowsTheTransferFunctionWhereItsValuesLie) {
  auto v = Volume::create({16, 16, 16}, VoxelType::Float32);
  ASSERT_TRUE(v.ok());
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) v->set_value(x, y, z, double(x + 16 * (y + 16 * z)) / 4095.0);
  TransferFunction tf;
  tf.points = {{0.0, {0, 0, 1}, 0.0}, {0.5, {0, 0, 1}, 0.0}, {0.51, {1, 0, 0}, 1.0}, {1.0, {1, 0, 0}, 1.0}};
  const Chart chart = cli::histogram_chart(v->histogram(), tf, "ramp", "a test");
  const Image image = chart.raster(1);
  const Histogram& h = v->histogram();
  auto column = [&](double value) {
    return int(HistogramPlotLayout::plot_left +
               (value - h.low()) / (h.high() - h.low()) * (HistogramPlotLayout::plot_right - HistogramPlotLayout::plot_left));
  };
  auto count = [&](int x, auto&& predicate) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) n += predicate(image.pixel(x, y));
    return n;
  };
  auto red = [](glm::vec4 p) { return p.r > 0.3f && p.b < 0.1f; };
  auto blue = [](glm::vec4 p) { return p.b > 0.3f && p.r < 0.1f; };
  const int high = column(0.75), low = column(0.25);
  // Above 0.5: the opacity fill reaches the top of the plot, and the colour strip is red.
  EXPECT_GT(count(high, red), int(0.8 * (HistogramPlotLayout::plot_bottom - HistogramPlotLayout::plot_top)));
  EXPECT_EQ(count(high, blue), 0);
  // Below: only the strip shows the colour, there is no fill.
  EXPECT_EQ(count(low, red), 0);
  EXPECT_GT(count(low, blue), 5);
  EXPECT_LT(count(low, blue), 20);
}

TEST(HistogramPlot, InfoWritesSvgAndPngOrRefuses) {
  test::TempDir dir;
  const std::string svg = dir.file("h.svg"), png = dir.file("h.png"), bad = dir.file("h.jpg");
  const auto s = test::run_vkvol({"info", "demo:shell?n=24", "--histogram", svg});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  std::ifstream in(svg);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("<polyline"), std::string::npos);
  EXPECT_NE(text.str().find("default auto"), std::string::npos) << "the subtitle names the transfer function";
  const auto p = test::run_vkvol({"info", "demo:shell?n=24", "--tf", "density", "--histogram", png});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("tf:           preset density"), std::string::npos) << p.out;
  std::ifstream png_in(png, std::ios::binary);
  char magic[4] = {};
  png_in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const auto b = test::run_vkvol({"info", "demo:shell?n=24", "--histogram", bad});
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find(".svg or .png"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace vkvol
