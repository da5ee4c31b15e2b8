#include "scene/transfer_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <optional>

#include "util/text.h"
#include "util/xml.h"

namespace vkvol::transfer_import {
namespace {

using json_util::Json;
constexpr double kPi = 3.14159265358979323846;

Error parse_error(std::string_view source, const std::string& what) {
  return make_error(ErrorCode::Parse, util::printable(source) + ": " + what);
}

// ---- Colour spaces (display sRGB in, linear RGB out) ---------------------------------------------

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
glm::dvec3 srgb_to_linear(glm::dvec3 c) { return {srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)}; }

// CIELAB under D65, from and to linear RGB (sRGB primaries), as VTK converts.
constexpr glm::dvec3 kWhite{0.9505, 1.0, 1.089};
glm::dvec3 linear_to_lab(glm::dvec3 c) {
  const glm::dvec3 xyz{0.4124 * c.r + 0.3576 * c.g + 0.1805 * c.b, 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b,
                       0.0193 * c.r + 0.1192 * c.g + 0.9505 * c.b};
  auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  const double fx = f(xyz.x / kWhite.x), fy = f(xyz.y / kWhite.y), fz = f(xyz.z / kWhite.z);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}
glm::dvec3 lab_to_linear(glm::dvec3 lab) {
  const double fy = (lab.x + 16.0) / 116.0, fx = fy + lab.y / 500.0, fz = fy - lab.z / 200.0;
  auto inv = [](double t) { return t * t * t > 0.008856 ? t * t * t : (t - 16.0 / 116.0) / 7.787; };
  const glm::dvec3 xyz{kWhite.x * inv(fx), kWhite.y * inv(fy), kWhite.z * inv(fz)};
  const glm::dvec3 rgb{3.2406 * xyz.x - 1.5372 * xyz.y - 0.4986 * xyz.z,
                       -0.9689 * xyz.x + 1.8758 * xyz.y + 0.0415 * xyz.z,
                       0.0557 * xyz.x - 0.2040 * xyz.y + 1.0570 * xyz.z};
  return glm::clamp(rgb, 0.0, 1.0);
}

glm::dvec3 rgb_to_hsv(glm::dvec3 c) {
  const double hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b}), d = hi - lo;
  double h = 0.0;
  if (d > 0.0) {
    if (hi == c.r) h = (c.g - c.b) / d / 6.0;
    else if (hi == c.g) h = (2.0 + (c.b - c.r) / d) / 6.0;
    else h = (4.0 + (c.r - c.g) / d) / 6.0;
    if (h < 0.0) h += 1.0;
  }
  return {h, hi > 0.0 ? d / hi : 0.0, hi};
}
glm::dvec3 hsv_to_rgb(glm::dvec3 hsv) {
  const double h = 6.0 * (hsv.x - std::floor(hsv.x)), s = hsv.y, v = hsv.z;
  const int i = std::min(5, int(h));
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

// Moreland's diverging interpolation (Diverging Color Maps for Scientific Visualization, 2009) in
// polar Lab coordinates (M, s, h), with white inserted between two saturated, distant hues.
glm::dvec3 lab_to_msh(glm::dvec3 lab) {
  const double m = glm::length(lab);
  return {m, m > 0.0 ? std::acos(std::clamp(lab.x / m, -1.0, 1.0)) : 0.0, std::atan2(lab.z, lab.y)};
}
glm::dvec3 msh_to_lab(glm::dvec3 msh) {
  return {msh.x * std::cos(msh.y), msh.x * std::sin(msh.y) * std::cos(msh.z), msh.x * std::sin(msh.y) * std::sin(msh.z)};
}
double adjust_hue(glm::dvec3 msh, double m_unsaturated) {
  if (msh.x >= m_unsaturated) return msh.z;
  const double spin = msh.y * std::sqrt(m_unsaturated * m_unsaturated - msh.x * msh.x) / (msh.x * std::sin(msh.y));
  return msh.z > -kPi / 3.0 ? msh.z + spin : msh.z - spin;
}
glm::dvec3 diverging(glm::dvec3 lab1, glm::dvec3 lab2, double t) {
  glm::dvec3 a = lab_to_msh(lab1), b = lab_to_msh(lab2);
  double hue_gap = std::fabs(a.z - b.z);
  if (hue_gap > kPi) hue_gap = 2.0 * kPi - hue_gap;
  if (a.y > 0.05 && b.y > 0.05 && hue_gap > kPi / 3.0) {
    const double m_mid = std::max({a.x, b.x, 88.0});
    if (t < 0.5) {
      b = {m_mid, 0.0, 0.0};
      t *= 2.0;
    } else {
      a = {m_mid, 0.0, 0.0};
      t = 2.0 * t - 1.0;
    }
  }
  if (a.y < 0.05 && b.y > 0.05) a.z = adjust_hue(b, a.x);
  else if (b.y < 0.05 && a.y > 0.05) b.z = adjust_hue(a, b.x);
  return msh_to_lab((1.0 - t) * a + t * b);
}

enum class ColorSpace { Rgb, Lab, Diverging, Hsv, Step };

// Colour between two display-sRGB nodes, as linear RGB.
glm::dvec3 interpolate(ColorSpace space, glm::dvec3 c1, glm::dvec3 c2, double t) {
  switch (space) {
    case ColorSpace::Rgb: return srgb_to_linear(glm::mix(c1, c2, t));
    case ColorSpace::Step: return srgb_to_linear(t < 1.0 ? c1 : c2);
    case ColorSpace::Lab:
      return lab_to_linear(glm::mix(linear_to_lab(srgb_to_linear(c1)), linear_to_lab(srgb_to_linear(c2)), t));
    case ColorSpace::Diverging:
      return lab_to_linear(diverging(linear_to_lab(srgb_to_linear(c1)), linear_to_lab(srgb_to_linear(c2)), t));
    case ColorSpace::Hsv: {
      glm::dvec3 a = rgb_to_hsv(c1), b = rgb_to_hsv(c2);
      if (a.x - b.x > 0.5) a.x -= 1.0;  // the shorter way round (VTK's HSVWrap)
      else if (b.x - a.x > 0.5) b.x -= 1.0;
      return srgb_to_linear(hsv_to_rgb(glm::mix(a, b, t)));
    }
  }
  return srgb_to_linear(c1);
}

// ---- Piecewise functions as VTK evaluates them ---------------------------------------------------

struct ColorNode {
  double x;
  glm::dvec3 rgb;  // display sRGB
};
struct OpacityNode {
  double x, y, midpoint = 0.5, sharpness = 0.0;
};

glm::dvec3 color_at(const std::vector<ColorNode>& nodes, ColorSpace space, double x) {
  if (x <= nodes.front().x) return srgb_to_linear(nodes.front().rgb);
  if (x >= nodes.back().x) return srgb_to_linear(nodes.back().rgb);
  const auto upper = std::upper_bound(nodes.begin(), nodes.end(), x, [](double v, const ColorNode& n) { return v < n.x; });
  const ColorNode& a = *(upper - 1);
  const ColorNode& b = *upper;
  return interpolate(space, a.rgb, b.rgb, (x - a.x) / (b.x - a.x));
}

double opacity_at(const std::vector<OpacityNode>& nodes, double x) {
  if (x <= nodes.front().x) return nodes.front().y;
  if (x >= nodes.back().x) return nodes.back().y;
  const auto upper = std::upper_bound(nodes.begin(), nodes.end(), x, [](double v, const OpacityNode& n) { return v < n.x; });
  const OpacityNode& a = *(upper - 1);
  const OpacityNode& b = *upper;
  return vtk_piecewise(a.y, b.y, (x - a.x) / (b.x - a.x), a.midpoint, a.sharpness);
}

// Samples colour and opacity at every node of either, and densely inside segments whose curve is
// not a straight line in linear RGB (every colour segment: even RGB is interpolated in display
// values) or in opacity (midpoint or sharpness not the default).
std::vector<ControlPoint> sample(const std::vector<ColorNode>& colors, ColorSpace space,
                                 const std::vector<OpacityNode>& opacities) {
  constexpr int kSubdivisions = 16;
  std::vector<double> xs;
  for (std::size_t i = 0; i < colors.size(); ++i) {
    xs.push_back(colors[i].x);
    if (i + 1 < colors.size())
      for (int k = 1; k < kSubdivisions; ++k)
        xs.push_back(colors[i].x + (colors[i + 1].x - colors[i].x) * k / kSubdivisions);
  }
  for (std::size_t i = 0; i < opacities.size(); ++i) {
    xs.push_back(opacities[i].x);
    const bool curved = std::fabs(opacities[i].midpoint - 0.5) > 1e-9 || opacities[i].sharpness >= 0.01;
    if (curved && i + 1 < opacities.size())
      for (int k = 1; k < kSubdivisions; ++k)
        xs.push_back(opacities[i].x + (opacities[i + 1].x - opacities[i].x) * k / kSubdivisions);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<ControlPoint> points;
  for (double x : xs) {
    ControlPoint p;
    p.value = x;
    p.color = glm::clamp(color_at(colors, space, x), 0.0, 1.0);
    p.alpha = std::clamp(opacity_at(opacities, x), 0.0, 1.0);
    points.push_back(p);
  }
  return points;
}

// A list of numbers "N v1 v2 ... vN" (Slicer's encoding); N must be a multiple of `group`.
Result<std::vector<double>> counted_numbers(const std::string& text, std::size_t group, const std::string& what,
                                            std::string_view source) {
  std::vector<double> values;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    double v = 0.0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || !std::isfinite(v)) return parse_error(source, what + " is not a list of numbers");
    values.push_back(v);
    p = next;
  }
  if (values.empty()) return parse_error(source, what + " is empty");
  const double count = values.front();
  values.erase(values.begin());
  if (count != double(values.size()) || values.size() % group != 0 || values.empty())
    return parse_error(source, what + " must give its count and then " + std::to_string(group) +
                                   " numbers per point (got " + util::printable(text.substr(0, 60)) + ")");
  return values;
}

// Builds the vkvol function from Slicer's three lists and shading flags.
Result<TransferFunction> from_slicer_lists(const std::string& opacity_text, const std::string& gradient_text,
                                           const std::string& color_text, bool shade, std::string_view source,
                                           std::vector<std::string>& warnings) {
  VKVOL_ASSIGN(const std::vector<double> o, counted_numbers(opacity_text, 2, "scalar opacity", source));
  VKVOL_ASSIGN(const std::vector<double> c, counted_numbers(color_text, 4, "colour transfer", source));
  std::vector<OpacityNode> opacities;
  for (std::size_t i = 0; i < o.size(); i += 2) opacities.push_back({o[i], o[i + 1]});
  std::vector<ColorNode> colors;
  for (std::size_t i = 0; i < c.size(); i += 4) colors.push_back({c[i], {c[i + 1], c[i + 2], c[i + 3]}});
  auto by_x = [](const auto& a, const auto& b) { return a.x < b.x; };
  std::stable_sort(opacities.begin(), opacities.end(), by_x);
  std::stable_sort(colors.begin(), colors.end(), by_x);
  if (!gradient_text.empty()) {
    VKVOL_ASSIGN(const std::vector<double> g, counted_numbers(gradient_text, 2, "gradient opacity", source));
    bool constant_one = true;
    for (std::size_t i = 1; i < g.size(); i += 2) constant_one = constant_one && g[i] == 1.0;
    if (!constant_one)
      warnings.push_back(util::printable(source) + ": gradient opacity is not applied (vkvol's opacity depends on "
                                                   "the value only)");
  }
  if (shade)
    warnings.push_back(util::printable(source) + ": Phong shading parameters (ambient, diffuse, specular) are not "
                                                 "applied; vkvol lights the volume with its own light and shadows");
  TransferFunction tf;
  tf.reference_length = 1.0;  // VTK's scalar opacity unit distance, which Slicer keeps
  tf.points = sample(colors, ColorSpace::Rgb, opacities);
  return tf;
}

std::optional<ColorSpace> color_space(const std::string& name) {
  const std::string n = util::lower_ascii(name);
  if (n == "rgb") return ColorSpace::Rgb;
  if (n == "lab" || n == "cielab") return ColorSpace::Lab;
  if (n == "diverging") return ColorSpace::Diverging;
  if (n == "hsv") return ColorSpace::Hsv;
  if (n == "step") return ColorSpace::Step;
  return std::nullopt;
}

Result<std::vector<double>> json_numbers(const Json& preset, const char* key, std::size_t group,
                                         std::string_view source) {
  std::vector<double> values;
  const auto it = preset.find(key);
  if (it == preset.end()) return values;
  if (!it->is_array()) return parse_error(source, std::string("'") + key + "' must be an array of numbers");
  for (const Json& v : *it) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      return parse_error(source, std::string("'") + key + "' must be an array of finite numbers");
    values.push_back(v.get<double>());
  }
  if (values.size() % group != 0)
    return parse_error(source, std::string("'") + key + "' must hold " + std::to_string(group) + " numbers per point");
  return values;
}

}  // namespace

double vtk_piecewise(double y1, double y2, double s, double midpoint, double sharpness) {
  midpoint = std::clamp(midpoint, 1e-9, 1.0 - 1e-9);
  // The midpoint moves to s = 0.5 linearly.
  s = s < midpoint ? 0.5 * s / midpoint : 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
  if (sharpness > 0.99) return s < 0.5 ? y1 : y2;
  if (sharpness < 0.01) return (1.0 - s) * y1 + s * y2;
  // Sharper curves compress towards the midpoint, then a Hermite segment whose end slopes shrink
  // with the sharpness; clamped so the curve never overshoots its ends.
  if (s < 0.5) s = 0.5 * std::pow(2.0 * s, 1.0 + 10.0 * sharpness);
  else if (s > 0.5) s = 1.0 - 0.5 * std::pow(2.0 * (1.0 - s), 1.0 + 10.0 * sharpness);
  const double ss = s * s, sss = ss * s;
  const double h1 = 2 * sss - 3 * ss + 1, h2 = -2 * sss + 3 * ss, h3 = sss - 2 * ss + s, h4 = sss - ss;
  const double slope = (1.0 - sharpness) * (y2 - y1);
  const double y = h1 * y1 + h2 * y2 + h3 * slope + h4 * slope;
  return std::clamp(y, std::min(y1, y2), std::max(y1, y2));
}

bool is_paraview_preset(const Json& j) {
  if (j.is_array()) return !j.empty() && j.front().is_object() && (j.front().contains("RGBPoints") || j.front().contains("Name"));
  return j.is_object() && j.contains("RGBPoints");
}

Result<TransferFunction> from_paraview(const Json& j, std::string_view entry, std::string_view source,
                                       std::vector<std::string>& warnings) {
  // The preset: by name, or the only one.
  const Json* preset = nullptr;
  std::vector<std::string> names;
  const auto consider = [&](const Json& p) {
    if (!p.is_object()) return;
    const std::string name = p.contains("Name") && p["Name"].is_string() ? p["Name"].get<std::string>() : "";
    names.push_back(name);
    if (!entry.empty() && name == entry) preset = &p;
  };
  if (j.is_array()) {
    for (const Json& p : j) consider(p);
  } else {
    consider(j);
  }
  if (entry.empty() && names.size() == 1) preset = j.is_array() ? &j.front() : &j;
  if (!preset) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + util::printable(n);
    return make_error(ErrorCode::InvalidArgument,
                      util::printable(source) + (entry.empty() ? ": holds several presets; choose one as FILE#NAME ("
                                                               : ": has no preset '" + util::printable(entry) + "' (") +
                          list + ")");
  }
  if (!preset->contains("RGBPoints")) {
    if (preset->contains("IndexedColors") || preset->contains("Annotations"))
      return make_error(ErrorCode::Unsupported, util::printable(source) +
                                                    ": a categorical (indexed) colour preset has no continuous map "
                                                    "to render a volume with");
    return parse_error(source, "the preset has no RGBPoints");
  }
  VKVOL_ASSIGN(const std::vector<double> rgb, json_numbers(*preset, "RGBPoints", 4, source));
  VKVOL_ASSIGN(const std::vector<double> alpha, json_numbers(*preset, "Points", 4, source));
  if (rgb.empty()) return parse_error(source, "'RGBPoints' is empty");
  ColorSpace space = ColorSpace::Rgb;
  if (const auto it = preset->find("ColorSpace"); it != preset->end()) {
    const auto named = it->is_string() ? color_space(it->get<std::string>()) : std::nullopt;
    if (!named) {
      warnings.push_back(util::printable(source) + ": colour space " + util::printable(it->dump()) +
                         " is not one vkvol knows (RGB, Lab, Diverging, HSV, Step); interpolating in RGB");
    } else {
      space = *named;
    }
  }
  std::vector<ColorNode> colors;
  for (std::size_t i = 0; i < rgb.size(); i += 4) colors.push_back({rgb[i], {rgb[i + 1], rgb[i + 2], rgb[i + 3]}});
  for (const ColorNode& c : colors)
    if (glm::any(glm::lessThan(c.rgb, glm::dvec3(0.0))) || glm::any(glm::greaterThan(c.rgb, glm::dvec3(1.0))))
      return parse_error(source, "an RGBPoints colour is outside [0, 1]");
  std::vector<OpacityNode> opacities;
  for (std::size_t i = 0; i < alpha.size(); i += 4) opacities.push_back({alpha[i], alpha[i + 1], alpha[i + 2], alpha[i + 3]});
  auto by_x = [](const auto& a, const auto& b) { return a.x < b.x; };
  std::stable_sort(colors.begin(), colors.end(), by_x);
  std::stable_sort(opacities.begin(), opacities.end(), by_x);
  if (opacities.empty()) {
    // ParaView's own opacity for a colour-only preset: a line from 0 to 1 across the range.
    opacities = {{colors.front().x, 0.0}, {colors.back().x, 1.0}};
    warnings.push_back(util::printable(source) + ": the preset has no opacity 'Points'; using ParaView's default, "
                                                 "a linear ramp from 0 to 1");
  }
  // Values inside [-1, 1] are a normalised preset: ParaView rescales each curve's span onto the
  // data range when it applies it.
  bool normalized = true;
  for (const ColorNode& c : colors) normalized = normalized && std::fabs(c.x) <= 1.0;
  for (const OpacityNode& o : opacities) normalized = normalized && std::fabs(o.x) <= 1.0;
  if (normalized) {
    const auto rescale = [](auto& nodes) {
      const double lo = nodes.front().x, hi = nodes.back().x;
      for (auto& n : nodes) n.x = hi > lo ? (n.x - lo) / (hi - lo) : 0.5;
    };
    rescale(colors);
    rescale(opacities);
  }
  TransferFunction tf;
  tf.normalized = normalized;
  tf.reference_length = 1.0;  // VTK's scalar opacity unit distance
  tf.points = sample(colors, space, opacities);
  return tf;
}

Result<TransferFunction> from_slicer_vp(std::string_view text, std::string_view source,
                                        std::vector<std::string>& warnings) {
  // Six numbers (interpolation, shading, diffuse, ambient, specular, specular power), one per
  // line, then the scalar opacity, gradient opacity and colour lists, one per line.
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t nl = text.find('\n', at);
    std::string line(text.substr(at, nl == std::string_view::npos ? std::string_view::npos : nl - at));
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
    if (nl == std::string_view::npos) break;
    at = nl + 1;
  }
  if (lines.size() < 9)
    return parse_error(source, "a Slicer volume property (.vp) needs 9 lines: interpolation, shading, diffuse, "
                               "ambient, specular, specular power, scalar opacity, gradient opacity, colour");
  if (lines.size() > 9) warnings.push_back(util::printable(source) + ": lines after the ninth are ignored");
  return from_slicer_lists(lines[6], lines[7], lines[8], lines[1] == "1", source, warnings);
}

Result<TransferFunction> from_slicer_presets(std::string_view text, std::string_view entry, std::string_view source,
                                             std::vector<std::string>& warnings) {
  VKVOL_ASSIGN(const util::XmlElement root, util::parse_xml(text, std::string(source), {.kind = "Slicer presets XML"}));
  std::vector<const util::XmlElement*> properties;
  const std::function<void(const util::XmlElement&)> collect = [&](const util::XmlElement& e) {
    if (e.name == "VolumeProperty") properties.push_back(&e);
    for (const util::XmlElement& c : e.children) collect(c);
  };
  collect(root);
  const util::XmlElement* chosen = nullptr;
  std::string names;
  for (const util::XmlElement* p : properties) {
    const std::string* name = p->attribute("name");
    names += (names.empty() ? "" : ", ") + util::printable(name ? *name : "");
    if (!entry.empty() && name && *name == entry) chosen = p;
  }
  if (entry.empty() && properties.size() == 1) chosen = properties.front();
  if (!chosen) {
    if (properties.empty()) return parse_error(source, "no <VolumeProperty> element");
    return make_error(ErrorCode::InvalidArgument,
                      util::printable(source) + (entry.empty() ? ": holds several presets; choose one as FILE#NAME ("
                                                               : ": has no preset '" + util::printable(entry) + "' (") +
                          names + ")");
  }
  const std::string* opacity = chosen->attribute("scalarOpacity");
  const std::string* color = chosen->attribute("colorTransfer");
  if (!opacity || !color) return parse_error(source, "the VolumeProperty lacks scalarOpacity or colorTransfer");
  const std::string* gradient = chosen->attribute("gradientOpacity");
  const std::string* shade = chosen->attribute("shade");
  return from_slicer_lists(*opacity, gradient ? *gradient : "", *color, shade && *shade == "1", source, warnings);
}

}  // namespace vkvol::transfer_import
