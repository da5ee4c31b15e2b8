#include "vkvol/render_settings.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "vkvol/limits.h"

namespace vkvol {

namespace {

std::string number_text(double v) {
  std::ostringstream ss;
  ss.precision(17);
  ss << v;
  return ss.str();
}

}  // namespace

std::span<const Technique> all_techniques() {
  static constexpr Technique kAll[] = {Technique::ViewAligned, Technique::AxisAligned, Technique::HalfAngle,
                                       Technique::Translucent};
  return kAll;
}

const char* to_string(Technique t) {
  switch (t) {
    case Technique::ViewAligned: return "view-aligned";
    case Technique::AxisAligned: return "axis-aligned";
    case Technique::HalfAngle: return "half-angle";
    case Technique::Translucent: return "translucent";
  }
  return "unknown";
}

const char* to_string(Precision p) {
  switch (p) {
    case Precision::Unorm8: return "8";
    case Precision::Float16: return "16f";
    case Precision::Float32: return "32f";
    case Precision::Auto: return "auto";
  }
  return "unknown";
}

const char* to_string(Preintegration p) {
  switch (p) {
    case Preintegration::Off: return "off";
    case Preintegration::On: return "on";
    case Preintegration::Auto: return "auto";
  }
  return "unknown";
}

Result<Preintegration> parse_preintegration(std::string_view name) {
  for (Preintegration p : {Preintegration::Off, Preintegration::On, Preintegration::Auto})
    if (name == to_string(p)) return p;
  return make_error(ErrorCode::InvalidArgument,
                    "unknown pre-integration '" + printable(name) + "' (expected off, on or auto)");
}

Result<Technique> parse_technique(std::string_view name) {
  std::string names;
  for (Technique t : all_techniques()) {
    if (name == to_string(t)) return t;
    names += (names.empty() ? "" : ", ") + std::string(to_string(t));
  }
  return make_error(ErrorCode::InvalidArgument, "unknown technique '" + std::string(name) + "' (available: " + names + ")");
}

Result<Precision> parse_precision(std::string_view name) {
  if (name == "8") return Precision::Unorm8;
  if (name == "16f") return Precision::Float16;
  if (name == "32f") return Precision::Float32;
  if (name == "auto") return Precision::Auto;
  return make_error(ErrorCode::InvalidArgument,
                    "unknown precision '" + std::string(name) + "' (expected 8, 16f, 32f or auto)");
}

std::vector<ClipPlane> RenderSettings::clip_half_spaces() const {
  std::vector<ClipPlane> out;
  if (crop) {
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 n(0.0);
      n[a] = 1.0;
      out.push_back({n, -crop->min[a]});   // x >= min
      out.push_back({-n, crop->max[a]});   // x <= max
    }
  }
  for (const ClipPlane& c : clip_planes) {
    const double n = glm::length(c.normal);
    if (n > 0.0 && std::isfinite(n)) out.push_back({c.normal / n, c.offset / n});
  }
  return out;
}

Result<void> RenderSettings::validate() const {
  auto bad = [](const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); };
  if (width < 1 || width > kMaxImageSize) {
    return bad("width must be in [1, " + std::to_string(kMaxImageSize) + "] (got " + std::to_string(width) + ")");
  }
  if (height < 1 || height > kMaxImageSize) {
    return bad("height must be in [1, " + std::to_string(kMaxImageSize) + "] (got " + std::to_string(height) + ")");
  }
  if (supersample < 1 || supersample > kMaxSupersample) {
    return bad("supersample must be in [1, " + std::to_string(kMaxSupersample) + "] (got " + std::to_string(supersample) +
               ")");
  }
  if (std::max(width, height) * supersample > kMaxImageSize) {
    return bad("the supersampled image (" + std::to_string(width * supersample) + "x" +
               std::to_string(height * supersample) + ") exceeds " + std::to_string(kMaxImageSize) + " pixels a side");
  }
  if (slices < 1 || slices > kMaxSlices) {
    return bad("slices must be in [1, " + std::to_string(kMaxSlices) + "] (got " + std::to_string(slices) + ")");
  }
  if (!std::isfinite(sample_distance_world) || sample_distance_world < 0.0) {
    return bad("sample_distance must be finite and >= 0 (got " + number_text(sample_distance_world) + ")");
  }
  static constexpr const char* kChannel[4] = {"r", "g", "b", "a"};
  for (int c = 0; c < 4; ++c) {
    const double v = background[c];
    const std::string name = std::string("background.") + kChannel[c];
    if (!std::isfinite(v)) return bad(name + " must be finite");
    if (v < 0.0) return bad(name + " must be >= 0 (got " + number_text(v) + ")");
    if (v > kMaxRadiance) return bad(name + " must be at most " + number_text(kMaxRadiance) + " (got " + number_text(v) + ")");
    if (c == 3 && v > 1.0) return bad(name + " must be in [0, 1] (got " + number_text(v) + ")");
  }
  if (crop) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(crop->min[a]) || !std::isfinite(crop->max[a]) || !(crop->min[a] < crop->max[a]))
        return bad(std::string("crop must be finite with min < max on every axis (axis ") + "xyz"[a] + ": " +
                   number_text(crop->min[a]) + " .. " + number_text(crop->max[a]) + ")");
  }
  if (clip_planes.size() > std::size_t(kMaxClipPlanes))
    return bad("at most " + std::to_string(kMaxClipPlanes) + " clip planes (got " + std::to_string(clip_planes.size()) + ")");
  for (std::size_t i = 0; i < clip_planes.size(); ++i) {
    const ClipPlane& c = clip_planes[i];
    const double n = glm::length(c.normal);
    if (!std::isfinite(n) || !(n > 0.0) || !std::isfinite(c.offset) || !std::isfinite(c.offset / n))
      return bad("clip plane " + std::to_string(i + 1) + " needs a finite, non-zero normal and a finite offset");
  }
  switch (technique) {
    case Technique::ViewAligned:
    case Technique::AxisAligned:
    case Technique::HalfAngle:
    case Technique::Translucent: break;
    default: return bad("technique has an unknown value");
  }
  if (light_buffer_width < 0 || light_buffer_width > kMaxImageSize || light_buffer_height < 0 ||
      light_buffer_height > kMaxImageSize)
    return bad("light buffer size must be in [1, " + std::to_string(kMaxImageSize) + "] (or 0 for the image size)");
  if (!std::isfinite(phase_g) || phase_g <= -1.0 || phase_g >= 1.0)
    return bad("phase_g must be in (-1, 1) (got " + number_text(phase_g) + ")");
  if (!std::isfinite(termination_opacity) || termination_opacity <= 0.0 || termination_opacity > 1.0)
    return bad("termination_opacity must be in (0, 1] (got " + number_text(termination_opacity) + ")");
  switch (precision) {
    case Precision::Unorm8:
    case Precision::Float16:
    case Precision::Float32:
    case Precision::Auto: break;
    default: return bad("precision has an unknown value");
  }
  switch (preintegration) {
    case Preintegration::Off:
    case Preintegration::On:
    case Preintegration::Auto: break;
    default: return bad("preintegration has an unknown value");
  }
  return {};
}

}  // namespace vkvol
