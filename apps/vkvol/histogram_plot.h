// The plot `vkvol info --histogram` writes: a volume's value histogram (log counts) with the
// transfer function a render would use drawn over it, its colour filled up to its opacity.
#pragma once

#include <string>

#include "chart.h"
#include "vkvol/histogram.h"
#include "vkvol/transfer_function.h"

namespace vkvol::cli {

// Where the plot area lies in the chart (user units): values run linearly from the histogram's
// low() at plot_left to its high() at plot_right.
struct HistogramPlotLayout {
  static constexpr double width = 760, height = 434;
  static constexpr double plot_left = 70, plot_right = 700, plot_top = 76, plot_bottom = 342;
};

// `tf` is evaluated as the renderer does: baked over [value_min, value_max] of the volume.
Chart histogram_chart(const Histogram& histogram, const TransferFunction& tf, const std::string& title,
                      const std::string& subtitle);

enum class ChartFormat { Svg, Png };
// By the path's extension; a usage error for any other.
Result<ChartFormat> chart_format_of(const std::string& path);
// .svg as vector text, .png rasterised; written whole or not at all.
Result<void> write_chart(const std::string& path, const Chart& chart);

}  // namespace vkvol::cli
