#include "vkvol/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "scene/json_util.h"
#include "scene/transfer_function_json.h"
#include "scene/transfer_import.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol {

namespace {

// Clamps to [0,1]; NaN becomes 0 so a bad value can never poison a table.
double clamp_unit(double a) { return a > 0.0 ? std::min(a, 1.0) : 0.0; }

// Optical depth −ln(1 − α0) of one reference slab, capped so α0 = 1 stays finite.
double optical_depth(double alpha_ref) {
  return std::min(-std::log1p(-clamp_unit(alpha_ref)), kMaxOpticalDepth);
}

// CPU twin of a linear, clamp-to-edge 1D fetch at table coordinate t whose texel centres are the
// entries (entry i at t = i/(size−1)).
glm::dvec4 sample_linear(const std::vector<glm::vec4>& entries, double t) {
  if (entries.empty()) return glm::dvec4(0.0);
  const int size = static_cast<int>(entries.size());
  t = t > 0.0 ? std::min(t, 1.0) : 0.0;  // also maps NaN to the first texel
  const double u = t * (size - 1);
  const int i0 = std::min(static_cast<int>(std::floor(u)), size - 1);
  const int i1 = std::min(i0 + 1, size - 1);
  const double f = u - i0;
  const glm::dvec4 a(entries[static_cast<std::size_t>(i0)]);
  const glm::dvec4 b(entries[static_cast<std::size_t>(i1)]);
  return a + (b - a) * f;
}

std::string number_text(double v) {
  std::ostringstream ss;
  ss.precision(17);
  ss << v;
  return ss.str();
}

}  // namespace

double alpha_from_extinction(double sigma, double distance) {
  // expm1 keeps full relative precision for the tiny σΔ of thousands of thin slices.
  return -std::expm1(-std::max(sigma, 0.0) * std::max(distance, 0.0));
}

double extinction_from_alpha(double alpha_ref, double reference_length) {
  return optical_depth(alpha_ref) / reference_length;
}

double correct_opacity(double alpha_ref, double reference_length, double distance) {
  // 1 − (1 − α0)^(Δ/Δ0) via log1p/expm1: exact to a few ulp for α0 near 0 and near 1.
  return -std::expm1(-(std::max(distance, 0.0) / reference_length) * optical_depth(alpha_ref));
}

glm::dvec3 TransferTable::lookup_indirect(double value) const {
  if (indirect.empty()) return glm::dvec3(lookup(value).a);
  return glm::dvec3(sample_linear(indirect, to_unit(value)));
}

bool TransferFunction::has_transport() const {
  return std::any_of(points.begin(), points.end(), [](const ControlPoint& p) { return p.transport.has_value(); });
}

glm::dvec4 TransferTable::lookup(double value) const { return sample_linear(entries, to_unit(value)); }

Result<TransferFunction> transfer_function_from_json(const json_util::Json& j,
                                                     const json_util::Where& where) {
  using namespace json_util;
  VKVOL_TRY(expect_object(j, where));
  VKVOL_TRY(check_keys(j, where, {"reference_length", "value_space", "points", "surface", "indirect"}));
  TransferFunction tf;
  if (auto it = j.find("reference_length"); it != j.end()) {
    const Where w = where.key("reference_length");
    VKVOL_ASSIGN(tf.reference_length, get_number(*it, w));
    if (!(tf.reference_length > 0.0)) {
      return error_at(ErrorCode::InvalidArgument, w, "must be > 0 (got " + number_text(tf.reference_length) + ")");
    }
  }
  if (auto it = j.find("value_space"); it != j.end()) {
    const Where w = where.key("value_space");
    VKVOL_ASSIGN(const std::string space, get_string(*it, w));
    if (space == "normalized") {
      tf.normalized = true;
    } else if (space != "data") {
      return error_at(ErrorCode::InvalidArgument, w, "must be \"data\" or \"normalized\" (got \"" + space + "\")");
    }
  }
  const auto points_it = j.find("points");
  if (points_it == j.end()) return error_at(ErrorCode::Parse, where.key("points"), "is required");
  const Where pw = where.key("points");
  if (!points_it->is_array()) return error_at(ErrorCode::Parse, pw, "must be an array");
  for (std::size_t i = 0; i < points_it->size(); ++i) {
    const Json& pj = (*points_it)[i];
    const Where w = pw.index(i);
    VKVOL_TRY(expect_object(pj, w));
    VKVOL_TRY(check_keys(pj, w, {"value", "color", "alpha", "transport"}));
    ControlPoint p;
    const auto value_it = pj.find("value");
    if (value_it == pj.end()) return error_at(ErrorCode::Parse, w.key("value"), "is required");
    VKVOL_ASSIGN(p.value, get_number(*value_it, w.key("value")));
    if (auto it = pj.find("color"); it != pj.end()) {
      VKVOL_ASSIGN(p.color, get_vec<3>(*it, w.key("color")));
      for (int c = 0; c < 3; ++c) {
        if (p.color[c] < 0.0 || p.color[c] > 1.0) {
          return error_at(ErrorCode::InvalidArgument, w.key("color").index(static_cast<std::size_t>(c)),
                          "must be in [0, 1] (got " + number_text(p.color[c]) + ")");
        }
      }
    }
    if (auto it = pj.find("alpha"); it != pj.end()) {
      VKVOL_ASSIGN(p.alpha, get_number(*it, w.key("alpha")));
      if (p.alpha < 0.0 || p.alpha > 1.0) {
        return error_at(ErrorCode::InvalidArgument, w.key("alpha"),
                        "must be in [0, 1] (got " + number_text(p.alpha) + ")");
      }
    }
    if (auto it = pj.find("transport"); it != pj.end()) {
      VKVOL_ASSIGN(const glm::dvec3 t, get_vec<3>(*it, w.key("transport")));
      for (int c = 0; c < 3; ++c)
        if (t[c] < 0.0 || t[c] > 1.0)
          return error_at(ErrorCode::InvalidArgument, w.key("transport").index(static_cast<std::size_t>(c)),
                          "must be in [0, 1] (got " + number_text(t[c]) + ")");
      p.transport = t;
    }
    if (!tf.points.empty() && p.value < tf.points.back().value) {
      return error_at(ErrorCode::InvalidArgument, w.key("value"),
                      "must not be less than the previous point's value (" +
                          number_text(tf.points.back().value) + "); points are sorted by value");
    }
    tf.points.push_back(p);
  }
  if (auto it = j.find("surface"); it != j.end()) {
    const Where w = where.key("surface");
    VKVOL_TRY(expect_object(*it, w));
    VKVOL_TRY(check_keys(*it, w, {"weight", "gradient_low", "gradient_high", "specular", "shininess"}));
    SurfaceShading& s = tf.surface;
    struct Field { const char* key; double* value; double lo, hi; };
    const Field fields[] = {{"weight", &s.weight, 0.0, 1.0},
                            {"gradient_low", &s.gradient_low, 0.0, 1e300},
                            {"gradient_high", &s.gradient_high, 0.0, 1e300},
                            {"specular", &s.specular, 0.0, 1e300},
                            {"shininess", &s.shininess, 0.0, 1e4}};
    for (const Field& f : fields)
      if (auto v = it->find(f.key); v != it->end()) {
        VKVOL_ASSIGN(*f.value, get_number(*v, w.key(f.key)));
        if (*f.value < f.lo || *f.value > f.hi)
          return error_at(ErrorCode::InvalidArgument, w.key(f.key), "is out of range (got " + number_text(*f.value) + ")");
      }
    if (s.gradient_high < s.gradient_low)
      return error_at(ErrorCode::InvalidArgument, w.key("gradient_high"), "must not be less than gradient_low");
  }
  if (auto it = j.find("indirect"); it != j.end()) {
    const Where w = where.key("indirect");
    VKVOL_TRY(expect_object(*it, w));
    VKVOL_TRY(check_keys(*it, w, {"model", "blur_angle_deg", "blur_reference_distance", "blur_rule"}));
    IndirectLight& ind = tf.indirect;
    if (auto v = it->find("model"); v != it->end()) {
      VKVOL_ASSIGN(const std::string model, get_string(*v, w.key("model")));
      if (model == "kniss") ind.model = IndirectModel::Kniss;
      else if (model == "physical") ind.model = IndirectModel::Physical;
      else return error_at(ErrorCode::InvalidArgument, w.key("model"), "must be \"kniss\" or \"physical\"");
      // The physical model derives its spread from the medium: a hand-set one would be ignored.
      if (ind.model == IndirectModel::Physical)
        for (const char* key : {"blur_angle_deg", "blur_reference_distance", "blur_rule"})
          if (it->contains(key))
            return error_at(ErrorCode::InvalidArgument, w.key(key),
                            "is derived from the medium with \"model\": \"physical\"; remove it or use \"kniss\"");
    }
    if (auto v = it->find("blur_angle_deg"); v != it->end()) {
      VKVOL_ASSIGN(ind.blur_angle_deg, get_number(*v, w.key("blur_angle_deg")));
      if (ind.blur_angle_deg < 0.0 || ind.blur_angle_deg >= 180.0)
        return error_at(ErrorCode::InvalidArgument, w.key("blur_angle_deg"), "must be in [0, 180)");
    }
    if (auto v = it->find("blur_reference_distance"); v != it->end()) {
      VKVOL_ASSIGN(ind.blur_reference_distance, get_number(*v, w.key("blur_reference_distance")));
      if (!(ind.blur_reference_distance > 0.0))
        return error_at(ErrorCode::InvalidArgument, w.key("blur_reference_distance"), "must be > 0");
    }
    if (auto v = it->find("blur_rule"); v != it->end()) {
      VKVOL_ASSIGN(const std::string rule, get_string(*v, w.key("blur_rule")));
      if (rule == "distance") ind.rule = BlurRule::Distance;
      else if (rule == "per-slice") ind.rule = BlurRule::PerSlice;
      else return error_at(ErrorCode::InvalidArgument, w.key("blur_rule"), "must be \"distance\" or \"per-slice\"");
    }
  }
  return tf;
}

Result<TransferFunction> TransferFunction::from_json(std::string_view text, std::string_view source) {
  VKVOL_ASSIGN(const json_util::Json j, json_util::parse_text(text, source));
  if (!j.is_object()) {
    return make_error(ErrorCode::Parse, std::string(source) + ": a transfer function must be a JSON object");
  }
  return transfer_function_from_json(j, json_util::Where{source, ""});
}

std::string TransferFunction::to_json() const {
  json_util::Json j;
  j["reference_length"] = reference_length;
  j["value_space"] = normalized ? "normalized" : "data";
  j["points"] = json_util::Json::array();
  for (const ControlPoint& p : points) {
    json_util::Json pj;
    pj["value"] = p.value;
    pj["color"] = {p.color.r, p.color.g, p.color.b};
    pj["alpha"] = p.alpha;
    if (p.transport) pj["transport"] = {p.transport->r, p.transport->g, p.transport->b};
    j["points"].push_back(pj);
  }
  j["surface"] = {{"weight", surface.weight},
                  {"gradient_low", surface.gradient_low},
                  {"gradient_high", surface.gradient_high},
                  {"specular", surface.specular},
                  {"shininess", surface.shininess}};
  json_util::Json ind;
  ind["model"] = indirect.model == IndirectModel::Physical ? "physical" : "kniss";
  if (indirect.model == IndirectModel::Kniss) {
    ind["blur_angle_deg"] = indirect.blur_angle_deg;
    ind["blur_reference_distance"] = indirect.blur_reference_distance;
    ind["blur_rule"] = indirect.rule == BlurRule::PerSlice ? "per-slice" : "distance";
  }
  j["indirect"] = ind;
  return j.dump(2) + "\n";
}

Result<TransferFunction> TransferFunction::load(const std::string& spec, std::vector<std::string>* warnings) {
  // FILE, or FILE#NAME for one entry of a presets file (a file named with a '#' is taken whole).
  std::string path = spec, entry;
  std::error_code ec;
  if (const std::size_t hash = spec.rfind('#'); hash != std::string::npos && !std::filesystem::exists(spec, ec)) {
    path = spec.substr(0, hash);
    entry = spec.substr(hash + 1);
  }
  std::vector<std::string> ignored;
  std::vector<std::string>& notes = warnings ? *warnings : ignored;
  VKVOL_ASSIGN(const std::string text, util::read_text_file(path, "transfer function"));
  const std::string ext = util::lower_ascii(std::filesystem::path(path).extension().string());
  Result<TransferFunction> tf = make_error(ErrorCode::Internal, "unreachable");
  if (ext == ".vp") {
    tf = transfer_import::from_slicer_vp(text, path, notes);
  } else if (ext == ".xml" || ext == ".mrml") {
    tf = transfer_import::from_slicer_presets(text, entry, path, notes);
  } else {
    VKVOL_ASSIGN(const json_util::Json j, json_util::parse_text(text, path));
    if (transfer_import::is_paraview_preset(j)) {
      tf = transfer_import::from_paraview(j, entry, path, notes);
    } else if (!entry.empty()) {
      return make_error(ErrorCode::InvalidArgument, util::printable(path) + ": #" + util::printable(entry) +
                                                        " names an entry, but the file is a single vkvol transfer "
                                                        "function, not a ParaView or Slicer presets file");
    } else if (!j.is_object()) {
      return make_error(ErrorCode::Parse, util::printable(path) + ": a transfer function must be a JSON object (vkvol's "
                                                                  "form) or a ParaView preset");
    } else {
      tf = transfer_function_from_json(j, json_util::Where{path, ""});
    }
  }
  if (!tf.ok()) return tf;
  if (auto r = tf->validate(); !r.ok())
    return make_error(r.error().code, util::printable(path) + ": " + r.error().message);
  return tf;
}

Result<TransferFunction> TransferFunction::windowed(double window, double level, double value_min,
                                                    double value_max) const {
  if (!std::isfinite(window) || !(window > 0.0) || !std::isfinite(level))
    return make_error(ErrorCode::InvalidArgument, "window/level: the window must be finite and > 0 and the level "
                                                  "finite (got " + number_text(window) + ", " + number_text(level) + ")");
  TransferFunction out = *this;
  if (normalized) {
    const double lo = std::min(value_min, value_max), span = std::max(value_min, value_max) - lo;
    for (ControlPoint& p : out.points) p.value = lo + p.value * span;
    out.normalized = false;
  }
  // The span: from the last transparent point before the first visible one to the last point.
  std::size_t first = 0;
  while (first < out.points.size() && out.points[first].alpha <= 0.0) ++first;
  if (first == out.points.size())
    return make_error(ErrorCode::InvalidArgument, "window/level: the transfer function is transparent everywhere");
  if (first > 0) --first;
  const double from = out.points[first].value, to = out.points.back().value;
  if (!(to > from))
    return make_error(ErrorCode::InvalidArgument, "window/level: the transfer function's visible span is a single "
                                                  "value");
  const double low = level - 0.5 * window, scale = window / (to - from);
  for (ControlPoint& p : out.points) p.value = low + (p.value - from) * scale;
  return out;
}

Result<void> TransferFunction::validate() const {
  if (!std::isfinite(reference_length) || !(reference_length > 0.0)) {
    return make_error(ErrorCode::InvalidArgument,
                      "transfer function: reference_length must be finite and > 0 (got " +
                          number_text(reference_length) + ")");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ControlPoint& p = points[i];
    const std::string name = "transfer function: points[" + std::to_string(i) + "]";
    if (!std::isfinite(p.value)) {
      return make_error(ErrorCode::InvalidArgument, name + ".value must be finite");
    }
    if (i > 0 && p.value < points[i - 1].value) {
      return make_error(ErrorCode::InvalidArgument,
                        name + ".value " + number_text(p.value) + " is less than points[" +
                            std::to_string(i - 1) + "].value " + number_text(points[i - 1].value) +
                            "; points must be sorted by value");
    }
    for (int c = 0; c < 3; ++c) {
      if (!(p.color[c] >= 0.0 && p.color[c] <= 1.0)) {
        return make_error(ErrorCode::InvalidArgument, name + ".color[" + std::to_string(c) +
                                                          "] must be in [0, 1] (got " +
                                                          number_text(p.color[c]) + ")");
      }
    }
    if (!(p.alpha >= 0.0 && p.alpha <= 1.0)) {
      return make_error(ErrorCode::InvalidArgument,
                        name + ".alpha must be in [0, 1] (got " + number_text(p.alpha) + ")");
    }
  }
  return {};
}

TransferTable TransferFunction::bake(double value_min, double value_max, int size) const {
  size = std::max(size, 2);
  TransferTable table;
  if (normalized || points.empty()) {
    table.domain_min = std::min(value_min, value_max);
    table.domain_max = std::max(value_min, value_max);
  } else {
    table.domain_min = points.front().value;
    table.domain_max = points.back().value;
  }
  if (!(table.domain_max > table.domain_min)) {
    // A constant volume (or a single point): widen so to_unit() stays defined, by at least what
    // the value's magnitude can resolve (0.5 is lost on 1e20).
    const double pad = std::max(0.5, std::abs(table.domain_min) * 1e-6);
    table.domain_min -= pad;
    table.domain_max += pad;
  }

  // Point values in the table's coordinate: data values, or fractions of [value_min, value_max].
  const double lo = std::min(value_min, value_max);
  const double span = std::max(value_min, value_max) - lo;
  auto point_space = [&](double v) {
    if (!normalized) return v;
    return span > 0.0 ? (v - lo) / span : 0.5;  // constant data sits mid-ramp
  };

  table.entries.resize(static_cast<std::size_t>(size));
  const bool transport = has_transport();
  if (transport) table.indirect.resize(static_cast<std::size_t>(size));
  const double width = table.domain_max - table.domain_min;
  for (int i = 0; i < size; ++i) {
    glm::dvec3 color(0.0);
    double alpha = 0.0;
    glm::dvec3 carried(1.0);  // transport colour
    auto transport_of = [](const ControlPoint& p) { return p.transport.value_or(glm::dvec3(1.0 - p.alpha)); };
    if (!points.empty()) {
      // The last entry is exactly domain_max, so the end points fall on texel centres.
      const double v = i == size - 1 ? table.domain_max
                                     : table.domain_min + width * i / (size - 1);
      const double x = point_space(v);
      const auto upper = std::upper_bound(points.begin(), points.end(), x,
                                          [](double xv, const ControlPoint& p) { return xv < p.value; });
      if (upper == points.begin()) {
        color = points.front().color;
        alpha = points.front().alpha;
        carried = transport_of(points.front());
      } else if (upper == points.end()) {
        color = points.back().color;
        alpha = points.back().alpha;
        carried = transport_of(points.back());
      } else {
        // p0.value <= x < p1.value, so the segment has positive width even after a step.
        const ControlPoint& p0 = *(upper - 1);
        const ControlPoint& p1 = *upper;
        const double f = (x - p0.value) / (p1.value - p0.value);
        color = glm::mix(p0.color, p1.color, f);
        alpha = p0.alpha + (p1.alpha - p0.alpha) * f;
        carried = glm::mix(transport_of(p0), transport_of(p1), f);
      }
    }
    const double sigma = extinction_from_alpha(alpha, reference_length);
    table.entries[static_cast<std::size_t>(i)] =
        glm::vec4(static_cast<float>(color.r), static_cast<float>(color.g),
                  static_cast<float>(color.b), static_cast<float>(sigma));
    if (transport) {
      // τ_i = −ln(t)/Δ0 per channel, the transport colour being the indirect transmittance of Δ0.
      glm::vec4 tau(0.0f);
      for (int c = 0; c < 3; ++c) tau[c] = static_cast<float>(extinction_from_alpha(1.0 - carried[c], reference_length));
      table.indirect[static_cast<std::size_t>(i)] = tau;
    }
  }
  return table;
}

}  // namespace vkvol
