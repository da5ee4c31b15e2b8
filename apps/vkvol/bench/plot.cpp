#include "bench/plot.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "chart.h"

namespace vkvol::cli {
namespace {

std::string fmt(double v, int precision = 4) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

// Speed (x, GPU ms per frame, log) against error (y, relative RMSE, log), one colour per
// technique; the Pareto front of each technique joined by a line, its points labelled with the
// slice count. Filled circle 16f, hollow circle 32f, square 8-bit; smaller marks for reduced
// light buffers.
std::string svg_text(const std::vector<Point>& all, const std::string& scene, const std::string& subtitle) {
  std::vector<const Point*> pts;
  for (const Point& p : all)
    if (p.scene == scene && p.gpu_med > 0 && p.rel_rmse > 0 && std::isfinite(p.rel_rmse)) pts.push_back(&p);
  const double W = 760, H = 500, L = 80, R = 170, T = 50, B = 60;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point* p : pts) {
    x0 = std::min(x0, std::log10(p->gpu_med)), x1 = std::max(x1, std::log10(p->gpu_med));
    y0 = std::min(y0, std::log10(p->rel_rmse)), y1 = std::max(y1, std::log10(p->rel_rmse));
  }
  if (pts.empty()) x0 = 0, x1 = 1, y0 = -3, y1 = 0;
  x0 = std::floor(x0 * 4) / 4 - 0.05, x1 = std::ceil(x1 * 4) / 4 + 0.05;
  y0 = std::floor(y0 * 4) / 4 - 0.05, y1 = std::ceil(y1 * 4) / 4 + 0.05;
  if (x1 - x0 < 0.5) x1 = x0 + 0.5;
  if (y1 - y0 < 0.5) y1 = y0 + 0.5;
  auto X = [&](double ms) { return L + (std::log10(ms) - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double e) { return T + (y1 - std::log10(e)) / (y1 - y0) * (H - T - B); };
  auto colour = [](Technique t) {
    if (t == Technique::ViewAligned) return "#1f77b4";
    if (t == Technique::HalfAngle) return "#d62728";
    if (t == Technique::AxisAligned) return "#2ca02c";
    return "#9467bd";  // translucent
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << L << "\" y=\"22\" font-size=\"15\">" << svg_escaped(scene) << ": speed against error</text>\n"
    << "<text x=\"" << L << "\" y=\"38\" fill=\"#555\">" << svg_escaped(subtitle) << "</text>\n";
  // Decade and half-decade grid lines with labels.
  for (double e = std::ceil(x0 * 2) / 2; e <= x1; e += 0.5) {
    const double x = L + (e - x0) / (x1 - x0) * (W - L - R);
    s << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << x << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << fmt(std::pow(10.0, e), 3)
      << "</text>\n";
  }
  for (double e = std::ceil(y0 * 2) / 2; e <= y1; e += 0.5) {
    const double y = T + (y1 - e) / (y1 - y0) * (H - T - B);
    s << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << L - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << fmt(100.0 * std::pow(10.0, e), 3)
      << "%</text>\n";
  }
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"#333\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">GPU time per frame (ms, log)"
    << "</text>\n<text transform=\"translate(18," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">relative RMSE vs reference (log)</text>\n";
  // Pareto fronts.
  for (Technique t : all_techniques()) {
    std::vector<const Point*> front;
    for (const Point* p : pts)
      if (p->technique == t && p->pareto && p->variant == "planned") front.push_back(p);
    std::sort(front.begin(), front.end(), [](const Point* a, const Point* b) { return a->gpu_med < b->gpu_med; });
    if (front.size() > 1) {
      s << "<polyline fill=\"none\" stroke=\"" << colour(t) << "\" stroke-width=\"2\" stroke-opacity=\"0.6\" points=\"";
      for (const Point* p : front) s << X(p->gpu_med) << "," << Y(p->rel_rmse) << " ";
      s << "\"/>\n";
    }
    for (const Point* p : front)
      s << "<text x=\"" << X(p->gpu_med) + 7 << "\" y=\"" << Y(p->rel_rmse) - 6 << "\" fill=\"" << colour(t)
        << "\" font-size=\"10\">" << p->slices << "</text>\n";
  }
  for (const Point* p : pts) {
    const double x = X(p->gpu_med), y = Y(p->rel_rmse);
    const double r = (p->light_scale > 0 && p->light_scale < 1.0) ? 3.0 : 4.5;
    const std::string c = colour(p->technique);
    const std::string stroke = p->pareto ? "#000" : c;
    if (p->precision == Precision::Unorm8) {
      s << "<rect x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r << "\" height=\"" << 2 * r
        << "\" fill=\"" << c << "\" stroke=\"" << stroke << "\"/>\n";
    } else {
      s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\""
        << (p->precision == Precision::Float32 ? "white" : c) << "\" stroke=\"" << stroke
        << "\" stroke-width=\"1.5\"/>\n";
    }
  }
  // Legend.
  double ly = T + 10;
  const double lx = W - R + 15;
  auto legend = [&](const std::string& mark, const std::string& text) {
    s << mark << "<text x=\"" << lx + 14 << "\" y=\"" << ly + 4 << "\">" << text << "</text>\n";
    ly += 18;
  };
  for (Technique t : all_techniques()) {
    bool used = false;
    for (const Point* p : pts) used = used || p->technique == t;
    if (!used) continue;
    std::ostringstream m;
    m << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"" << colour(t) << "\"/>";
    legend(m.str(), to_string(t));
  }
  std::ostringstream m1, m2, m3, m4;
  m1 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"#888\"/>";
  legend(m1.str(), "16f buffers");
  m2 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"4.5\" fill=\"white\" stroke=\"#888\" stroke-width=\"1.5\"/>";
  legend(m2.str(), "32f buffers");
  m3 << "<rect x=\"" << lx - 4.5 << "\" y=\"" << ly - 4.5 << "\" width=\"9\" height=\"9\" fill=\"#888\"/>";
  legend(m3.str(), "8-bit buffers");
  m4 << "<circle cx=\"" << lx << "\" cy=\"" << ly << "\" r=\"3\" fill=\"#888\"/>";
  legend(m4.str(), "light buffer < image");
  legend("<line x1=\"" + fmt(lx - 6) + "\" y1=\"" + fmt(ly) + "\" x2=\"" + fmt(lx + 6) + "\" y2=\"" + fmt(ly) +
             "\" stroke=\"#555\" stroke-width=\"2\"/>",
         "Pareto front");
  legend("", "(black rim: on it;");
  legend("", " labels: slices)");
  s << "</svg>\n";
  return s.str();
}

}  // namespace vkvol::cli
