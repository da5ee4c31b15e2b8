#include "histogram_plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "flags.h"
#include "vkvol/output.h"

namespace vkvol::cli {
namespace {

// Round tick values 1, 2 or 5 × 10^k apart, about `target` of them over [lo, hi].
std::vector<double> ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw) {
      step = m * decade;
      break;
    }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

// At most `chars` characters, the middle elided.
std::string fitted(const std::string& text, std::size_t chars) {
  if (text.size() <= chars) return text;
  const std::size_t head = (chars - 3) / 2;
  return text.substr(0, head) + "..." + text.substr(text.size() - (chars - 3 - head));
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

}  // namespace

Chart histogram_chart(const Histogram& h, const TransferFunction& tf, const std::string& title, const std::string& subtitle) {
  using Layout = HistogramPlotLayout;
  const double W = Layout::width, H = Layout::height, L = Layout::plot_left, T = Layout::plot_top;
  const double pw = Layout::plot_right - L, ph = Layout::plot_bottom - T, strip = 14;
  Chart chart(W, H);
  const glm::dvec3 ink(0.1), faint(0.82), grey(0.62), muted(0.35);
  chart.text(L, 22, fitted(title, 72), ink, 15);
  // The subtitle (why this transfer function) on up to two lines, broken at a space.
  std::string rest = subtitle;
  for (double y : {40.0, 54.0}) {
    std::size_t cut = rest.size() <= 110 ? rest.size() : rest.rfind(' ', 110);
    if (cut == std::string::npos || cut == 0) cut = std::min<std::size_t>(rest.size(), 110);
    chart.text(L, y, y > 40.0 ? fitted(rest, 110) : rest.substr(0, cut), muted, 11);
    rest = cut < rest.size() ? rest.substr(cut + 1) : "";
    if (rest.empty()) break;
  }

  const double lo = h.low(), hi = h.high() > h.low() ? h.high() : h.low() + 1.0;
  auto X = [&](double value) { return L + (value - lo) / (hi - lo) * pw; };

  // One column per bin, or per plot unit when there are more bins than that.
  const int columns = std::max(1, std::min(h.bins(), int(pw)));
  std::vector<double> count(std::size_t(columns), 0.0);
  for (int b = 0; b < h.bins(); ++b)
    count[std::size_t(std::min(columns - 1, int(std::int64_t(b) * columns / std::max(1, h.bins()))))] += double(h.counts()[std::size_t(b)]);
  const double top = std::log10(1.0 + *std::max_element(count.begin(), count.end()));
  auto Y_count = [&](double c) { return T + ph - (top > 0.0 ? std::log10(1.0 + c) / top : 0.0) * ph; };
  auto Y_alpha = [&](double a) { return T + ph - std::clamp(a, 0.0, 1.0) * ph; };

  // Grid: decades of count on the left, opacity on the right, values below.
  for (double d = 1.0; std::log10(1.0 + d) <= top + 1e-12; d *= 10.0) {
    const double y = Y_count(d);
    chart.line({{L, y}, {L + pw, y}}, faint, 0.8);
    chart.text(L - 6, y + 4, d >= 1e4 ? "1e" + format_number(std::round(std::log10(d))) : format_number(d), muted, 11,
               TextAnchor::End);
  }
  for (double a : {0.0, 0.25, 0.5, 0.75, 1.0})
    chart.text(L + pw + 6, Y_alpha(a) + 4, format_number(a), muted, 11, TextAnchor::Start);
  const double strip_top = T + ph + 4;
  for (double t : ticks(lo, hi, 6)) {
    const double x = X(t);
    chart.line({{x, T}, {x, T + ph}}, faint, 0.8);
    chart.line({{x, strip_top + strip}, {x, strip_top + strip + 4}}, muted, 1.0);
    chart.text(x, strip_top + strip + 17, format_number(t), muted, 11, TextAnchor::Middle);
  }

  // The histogram's bars.
  const double column_width = pw / columns;
  for (int c = 0; c < columns; ++c)
    if (count[std::size_t(c)] > 0.0) {
      const double y = Y_count(count[std::size_t(c)]);
      chart.rect(L + c * column_width, y, column_width, T + ph - y, grey);
    }

  // The transfer function as the renderer samples it: its colour filled up to its opacity per
  // reference length, the opacity as a line, the colour alone in a strip under the axis.
  const TransferTable table = tf.bake(h.value_min(), h.value_max());
  const int samples = int(pw);
  std::vector<glm::dvec2> opacity_line;
  for (int i = 0; i < samples; ++i) {
    const double value = lo + (i + 0.5) / samples * (hi - lo);
    const glm::dvec4 e = table.lookup(value);
    const double alpha = alpha_from_extinction(e.w, tf.reference_length);
    const glm::dvec3 colour(srgb_encode(e.r), srgb_encode(e.g), srgb_encode(e.b));
    const double x = L + i * pw / samples;
    if (alpha > 0.0) chart.rect(x, Y_alpha(alpha), pw / samples, T + ph - Y_alpha(alpha), colour, 0.55);
    chart.rect(x, strip_top, pw / samples, strip, colour);
    opacity_line.push_back({L + (i + 0.5) * pw / samples, Y_alpha(alpha)});
  }
  chart.line(opacity_line, ink, 1.5);
  chart.line({{L, T}, {L + pw, T}, {L + pw, T + ph}, {L, T + ph}, {L, T}}, muted, 1.0);

  chart.text(L, T - 8, "voxels per value (log)", muted, 11);
  chart.text(W - 4, T - 8, "opacity", muted, 11, TextAnchor::End);
  chart.text(L + pw / 2, strip_top + strip + 34, "value", muted, 11, TextAnchor::Middle);
  const std::string legend = "grey: voxels per value; colour: the transfer function, filled up to its opacity (line) per " +
                             format_number(tf.reference_length) + " world units";
  chart.text(L, H - 22, legend, muted, 11);
  if (h.below() + h.above() > 0)
    chart.text(L, H - 8,
               std::to_string(h.below()) + " voxels below and " + std::to_string(h.above()) +
                   " above the plotted span (outliers; full range " + format_number(h.value_min()) + " .. " +
                   format_number(h.value_max()) + ")",
               muted, 11);
  return chart;
}

Result<ChartFormat> chart_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".svg") return ChartFormat::Svg;
  if (ext == ".png") return ChartFormat::Png;
  return value::usage("--histogram: '" + path + "' must end in .svg or .png");
}

Result<void> write_chart(const std::string& path, const Chart& chart) {
  VKVOL_ASSIGN(const ChartFormat format, chart_format_of(path));
  return format == ChartFormat::Svg ? write_text_file(path, chart.svg()) : write_image(path, chart.raster());
}

}  // namespace vkvol::cli
