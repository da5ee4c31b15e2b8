// Settings that control one render: the technique and its parameters, and what of the volume
// is cut away (crop box, clip planes).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol {

enum class Technique {
  ViewAligned,  // emission–absorption, slices perpendicular to the view axis
  AxisAligned,  // emission–absorption, three stacks of axis-aligned 2D slices
  HalfAngle,    // single scattering with volumetric shadows from one light
  Translucent,  // half-angle plus Kniss's chromatic, blurred indirect light and surface shading
};
// Eye and light buffer formats. Auto: the engine picks one per frame from the device and the
// slice count (RenderPlan says which and why): 32f on a CPU driver, where it costs what 16f does
// (2.4x less for translucency) and adds no rounding; on a GPU 16f up to 256 slices of view-aligned
// or half-angle slicing (16f's error floor is about 0.5 % there and grows with the slice count),
// else 32f.
enum class Precision { Unorm8, Float16, Float32, Auto };
// Pre-integrated classification (Engel, Kraus and Ertl 2001): each slab's optical depth and colour
// from the transfer function integrated between its front and back samples, so material between
// two slices' samples is not missed. Auto: the frame plan turns it on where it pays (a sharp
// transfer function) and says why (--explain).
enum class Preintegration { Off, On, Auto };

// Every technique, in the order help and errors list them.
std::span<const Technique> all_techniques();
// Whether the technique takes lights (half-angle and translucent).
constexpr bool is_lit(Technique t) { return t == Technique::HalfAngle || t == Technique::Translucent; }
const char* to_string(Technique t);
const char* to_string(Precision p);
const char* to_string(Preintegration p);
Result<Technique> parse_technique(std::string_view name);
Result<Precision> parse_precision(std::string_view name);  // "8", "16f", "32f", "auto"
Result<Preintegration> parse_preintegration(std::string_view name);  // "off", "on", "auto"

// A half-space that clipping keeps: the points p with dot(normal, p) + offset >= 0, the plane
// equation of OpenGL's clip planes (world units; `normal` need not be unit length).
struct ClipPlane {
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double offset = 0.0;
  double distance(glm::dvec3 p) const { return glm::dot(normal, p) + offset; }
  bool operator==(const ClipPlane&) const = default;
};

// An axis-aligned box that clipping keeps (world units), as six half-spaces.
struct CropBox {
  glm::dvec3 min{0.0}, max{1.0};
  bool operator==(const CropBox&) const = default;
};

struct RenderSettings {
  Technique technique = Technique::ViewAligned;
  int width = 512, height = 512;
  // Pixels rendered per output pixel along each axis, averaged into it (a box filter over the
  // pixel's area): thin, sharp structures alias less at n² times the eye passes' fragments. The
  // light buffer's default follows the output size, not the rendered one. 1: none; at most 8.
  int supersample = 1;
  int slices = 256;                      // across the box's depth range along the view axis
  double sample_distance_world = 0.0;    // > 0 overrides `slices`
  glm::dvec4 background{0.0, 0.0, 0.0, 1.0};  // straight (not premultiplied) RGBA
  Precision precision = Precision::Float16;   // eye (and light) buffer format
  // View-aligned and half-angle slicing; the others classify each sample alone.
  Preintegration preintegration = Preintegration::Off;

  // Half-angle lighting.
  // 0: the image size, raised towards a texel per voxel across the light's view of the volume, to
  // at most twice the image's side (--explain: "light buffer size").
  int light_buffer_width = 0, light_buffer_height = 0;
  double phase_g = 0.0;  // Henyey–Greenstein asymmetry in (−1, 1); 0 is isotropic (1/4π)

  // Early ray termination (front-to-back eye passes): a pixel whose accumulated alpha reaches
  // this stops receiving slices. It loses at most (1 − A)·max(c, b) per colour channel, c the
  // largest radiance per unit opacity behind it, b the premultiplied background (docs/MODEL.md);
  // 0.999 drops at most 1e-3 of the ray's weight. In (0, 1]; 1 turns termination off.
  double termination_opacity = 0.999;

  // Clipping: only what lies inside the crop box and inside every clip plane's half-space is
  // drawn or casts shadows, for eye and light passes alike (slice polygons cut, each sample
  // weighted by the part of its slab that is kept: docs/MODEL.md); the CPU reference clips its
  // rays and light paths the same way.
  std::optional<CropBox> crop;
  std::vector<ClipPlane> clip_planes;  // at most kMaxClipPlanes
  // The crop box's faces (when set) and the clip planes, each normal scaled to unit length, so
  // distance() is in world units: every half-space a sample must lie in.
  std::vector<ClipPlane> clip_half_spaces() const;

  static constexpr int kMaxClipPlanes = 6;
  static constexpr int kMaxSlices = 16384;
  static constexpr int kMaxImageSize = 16384;
  static constexpr int kMaxSupersample = 8;
  Result<void> validate() const;
  bool operator==(const RenderSettings&) const = default;
};

}  // namespace vkvol
