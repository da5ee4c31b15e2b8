#include "transfer_flags.h"

#include <filesystem>

#include "exit_status.h"
#include "vkvol/presets.h"

namespace vkvol::cli {

Result<void> set_transfer_function(const std::string& spec, Scene& scene) {
  // A preset by name, unless a file of that name is there.
  std::error_code ec;
  if (find_preset(spec) && !std::filesystem::exists(spec, ec)) {
    scene.preset = spec;
    scene.transfer_function.reset();
    return {};
  }
  // A bare word that is neither is most likely a mistyped preset.
  if (spec.find_first_of("./#") == std::string::npos && !std::filesystem::exists(spec, ec)) {
    std::string names;
    for (const Preset& p : presets()) names += (names.empty() ? "" : ", ") + std::string(p.name);
    return value::usage("--tf: no preset or file named '" + spec + "' (presets: " + names + ")");
  }
  std::vector<std::string> warnings;
  VKVOL_ASSIGN(scene.transfer_function, TransferFunction::load(spec, &warnings));
  scene.preset.clear();
  for (const std::string& w : warnings) warn(w);
  return {};
}

Result<void> TransferFlags::apply_to(Scene& scene) const {
  if (tf) VKVOL_TRY(set_transfer_function(*tf, scene));
  if (window.has_value() != level.has_value())
    return value::usage("--window and --level go together: give both (e.g. --window 2000 --level 500 for bone)");
  if (window) scene.window_level = glm::dvec2(*window, *level);
  if (surface) scene.surface = *surface;
  if (indirect) scene.indirect_model = *indirect;
  return {};
}

FlagGroup transfer_flag_group(TransferFlags& o) {
  std::string names;
  for (const Preset& p : presets()) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return {"Transfer function",
          {
              {"--tf", "NAME|FILE[#ENTRY]",
               "a preset (" + names + "; see vkvol presets), or a file: vkvol's JSON, a ParaView preset (.json) or a "
               "3D Slicer volume property (.vp) or presets file (.xml); #ENTRY picks one preset of several",
               "the scene's, else chosen from the data's histogram",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(o.tf, value::nonempty("--tf", v));
                 return {};
               }},
              {"--window", "W", "window width: the transfer function's visible span moved onto [L - W/2, L + W/2]",
               "none",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const double w, value::number("--window", v));
                 if (!(w > 0.0)) return value::usage("--window: must be > 0, got '" + std::string(v) + "'");
                 o.window = w;
                 return {};
               }},
              {"--level", "L", "window centre, in the data's units (HU for CT)", "none",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(o.level, value::number("--level", v));
                 return {};
               }},
              {"--surface", "W[,LOW,HIGH]",
               "surface shading for the lit techniques: weight W in [0, 1] of Blinn-Phong against volume "
               "scattering, reached where the gradient magnitude (data units per world unit) rises from LOW to "
               "HIGH (default 0,0: everywhere); builds a gradient volume (16 bytes a voxel)",
               "the transfer function's (none for presets and the default)",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const std::vector<double> n, value::numbers("--surface", v, 0));
                 if (n.size() != 1 && n.size() != 3)
                   return value::usage("--surface: expected W or W,LOW,HIGH, got '" + std::string(v) + "'");
                 SurfaceShading s;
                 s.weight = n[0];
                 if (n.size() == 3) s.gradient_low = n[1], s.gradient_high = n[2];
                 if (!(s.weight >= 0.0 && s.weight <= 1.0))
                   return value::usage("--surface: the weight must be in [0, 1], got " + format_number(s.weight));
                 if (!(s.gradient_low >= 0.0 && s.gradient_high >= s.gradient_low))
                   return value::usage("--surface: needs 0 <= LOW <= HIGH");
                 o.surface = s;
                 return {};
               }},
              {"--indirect", "kniss|physical",
               "translucency's indirect light: kniss, the transfer function's hand-set transport colours and blur "
               "(light never above the incident); physical, diffusion theory's fluence from the albedo, sigma and "
               "--phase-g, calibrated against the path tracer (docs/MODEL.md)",
               "the transfer function's (kniss unless it says \"model\": \"physical\")",
               [&o](std::string_view v) -> Result<void> {
                 if (v == "kniss") o.indirect = IndirectModel::Kniss;
                 else if (v == "physical") o.indirect = IndirectModel::Physical;
                 else return value::usage("--indirect: expected kniss or physical, got '" + std::string(v) + "'");
                 return {};
               }},
          }};
}

}  // namespace vkvol::cli
