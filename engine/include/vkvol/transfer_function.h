// Transfer function: maps a scalar value to reflective colour and opacity.
//
// Opacity is given *per reference length* Δ0 (world units): α0 is the opacity of a slab of
// thickness Δ0 of constant material. Internally it becomes extinction σ = −ln(1 − α0)/Δ0 (1/world
// unit), so a sample of length Δ has α = 1 − exp(−σΔ) = 1 − (1 − α0)^(Δ/Δ0). All conversions use
// log1p/expm1 so α near 0 or 1 and thousands of slices lose no precision.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol {

// Opacity of a constant-material slab of length `distance` given extinction `sigma`.
double alpha_from_extinction(double sigma, double distance);
// Extinction of a material whose slab of length `reference_length` has opacity `alpha_ref`.
// α0 = 1 gives kMaxOpticalDepth/reference_length rather than infinity.
double extinction_from_alpha(double alpha_ref, double reference_length);
// α' = 1 − (1 − α0)^(distance/reference_length), the classic opacity correction.
double correct_opacity(double alpha_ref, double reference_length, double distance);

// Optical depth at which a reference slab counts as opaque: exp(−69) ≈ 1e-30.
inline constexpr double kMaxOpticalDepth = 69.0;

struct ControlPoint {
  double value = 0.0;           // data value (or 0..1 of the data range when normalized)
  glm::dvec3 color{1.0};        // reflective colour, linear RGB in [0,1]
  double alpha = 0.0;           // opacity per reference length, [0,1]
  // Translucency (Kniss et al. 2002): the transport colour 1 − α_i, the fraction of indirect light
  // per channel that passes a reference length. Unset: 1 − alpha (indirect attenuated like direct).
  std::optional<glm::dvec3> transport;

  bool operator==(const ControlPoint&) const = default;
};

// Surface shading weight S from the gradient magnitude (data units per world unit):
// S = weight · smoothstep(gradient_low, gradient_high, |∇f|). S mixes volume scattering with
// Blinn–Phong surface shading: C = g·((1 − S)·phase + S·f_s).
struct SurfaceShading {
  double weight = 0.0;           // 0: no surface shading (and no gradient volume is built)
  double gradient_low = 0.0, gradient_high = 0.0;
  double specular = 0.3;         // specular coefficient of the normalised Blinn–Phong lobe
  double shininess = 32.0;

  bool operator==(const SurfaceShading&) const = default;
};

// How indirect light spreads as it travels (the blur of Kniss et al.).
enum class BlurRule {
  Distance,  // Gaussian whose variance grows linearly with distance: slice-count independent
  // Kniss 2002: a fixed disk of radius d·tan(θ/2) every slice, d being the slice distance the
  // material was tuned at (blur_reference_distance): the total spread grows with the slice count.
  PerSlice,
};
// What translucency's indirect light is (docs/MODEL.md, "Physical indirect light").
enum class IndirectModel {
  // Kniss et al. 2002 with hand-set parameters: transport colours, blur angle and distance; the
  // light is L0·max(T_d, T_i), never above L0.
  Kniss,
  // From the medium itself: the diffuse fluence of diffusion theory, marched along the light with
  // the albedo, σ and the phase asymmetry g, added to single scattering. Transport colours and
  // the blur parameters are derived, not set.
  Physical,
};

struct IndirectLight {
  IndirectModel model = IndirectModel::Kniss;
  double blur_angle_deg = 0.0;           // θ: the cone's full angle at the reference distance
  double blur_reference_distance = 1.0;  // world units; Distance rule: σ_blur(D) = D·tan(θ/2)
  BlurRule rule = BlurRule::Distance;

  bool operator==(const IndirectLight&) const = default;
};

// The table both the GPU and the CPU reference sample. Entry i holds (r, g, b, σ) at value
// domain_min + i/(size−1)·(domain_max − domain_min), so both ends of the domain fall exactly on
// texel centres; between entries it is linearly interpolated and beyond the ends clamped.
struct TransferTable {
  double domain_min = 0.0, domain_max = 1.0;
  std::vector<glm::vec4> entries;
  // (τ_i r, g, b, 0): indirect extinction per entry, same placement; empty when no point sets
  // a transport colour.
  std::vector<glm::vec4> indirect;

  // CPU twin of a linearly filtered, clamp-to-edge 1D texture fetch (done in double).
  glm::dvec4 lookup(double value) const;
  // Indirect extinction at a value; equals the direct σ in every channel when `indirect` is empty.
  glm::dvec3 lookup_indirect(double value) const;
  // Table coordinate in [0,1] of a data value (unclamped).
  double to_unit(double value) const { return (value - domain_min) / (domain_max - domain_min); }
};

class TransferFunction {
 public:
  std::vector<ControlPoint> points;  // sorted by value
  double reference_length = 1.0;     // Δ0, world units
  bool normalized = false;           // point values are fractions of the data range
  SurfaceShading surface;            // the lit techniques (half-angle, translucent)
  IndirectLight indirect;            // translucent technique only

  bool has_transport() const;
  bool operator==(const TransferFunction&) const = default;

  // Parses the JSON form (see docs/FORMATS.md). `source` names the file in error messages.
  static Result<TransferFunction> from_json(std::string_view text, std::string_view source);
  // The JSON form from_json reads back to an equal function (numbers to the last bit).
  std::string to_json() const;
  // Reads a file in any form vkvol reads (docs/FORMATS.md): its own JSON, a ParaView
  // colour/opacity preset (.json), a 3D Slicer volume property (.vp) or presets file (.xml); an
  // entry of a file holding several is chosen as FILE#NAME. What the file asks for that vkvol does
  // not apply is appended to `warnings`, one line each.
  static Result<TransferFunction> load(const std::string& spec, std::vector<std::string>* warnings = nullptr);

  // The same function with its value span moved linearly onto [level − window/2, level + window/2]
  // (window/level, as CT and MR viewers use it). The span runs from the last transparent point
  // before the first visible one to the last point, so the window is where the material appears.
  // A normalised function is made absolute over [value_min, value_max] first. Fails for a window
  // that is not finite and > 0, or a function without a visible span.
  Result<TransferFunction> windowed(double window, double level, double value_min, double value_max) const;

  // Checks sortedness, ranges and finiteness; the message names the offending point.
  Result<void> validate() const;

  // Bakes the table over the data range [value_min, value_max] (used when `normalized`, and as the
  // table domain otherwise if the points lie inside it).
  TransferTable bake(double value_min, double value_max, int size = 1024) const;
};

}  // namespace vkvol
