// Command line of the vkvol tool, parsed into a plain struct. The engine never sees argv; every
// flag that overrides a scene value is optional so "not given" differs from "given the default".
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"

namespace vkvol::cli {

enum class Command { None, Help, Version, Render, Info, SwitchingReport, Bench };

struct CliOptions {
  Command command = Command::None;
  bool help = false;  // `vkvol render --help` / `vkvol info --help`

  // render
  std::string scene_path;                      // optional positional SCENE.json
  std::optional<std::string> volume;           // --volume
  std::optional<std::string> tf_path;          // --tf
  std::optional<Technique> technique;          // --technique
  std::optional<int> slices;                   // --slices
  std::optional<double> sample_distance;       // --sample-distance
  std::optional<double> error_target;          // --error: relative RMSE; chooses slices and precision
  std::optional<glm::ivec2> size;              // --size WxH
  std::optional<glm::dvec3> camera_dir, camera_pos, camera_target, camera_up;
  std::optional<double> fov_deg;               // --fov
  bool ortho = false;                          // --ortho
  std::optional<glm::dvec4> background;        // --background
  std::optional<Precision> precision;          // --precision
  bool exr_float = false;                      // --exr-float
  std::string device;                          // --device; empty: the engine's choice
  bool validate = false;                       // --validate
  bool reference = false;                      // --reference: CPU renderer instead of the GPU
  double reference_step = 0.0;                 // --reference-step; 0: the reference's default
  bool quiet = false;                          // --quiet
  bool explain = false;                        // --explain: print the render plan to stdout
  bool explain_only = false;                   // --explain-only: print it and render nothing
  bool no_prune = false;                       // --no-prune: render the full model
  std::vector<std::string> outputs;            // -o, repeatable; empty: the scene's "output"

  // the light (half-angle); any of these replaces the scene's first light or the default one
  std::optional<glm::dvec3> light_dir, light_pos, light_color;
  std::optional<double> light_intensity;
  std::optional<glm::ivec2> light_buffer;      // --light-buffer WxH
  std::optional<double> phase_g;               // --phase-g
  std::optional<double> termination_opacity;   // --termination-opacity

  // volume loading (render and info)
  std::optional<glm::ivec3> raw_dims;
  std::optional<std::string> raw_type;
  std::optional<glm::dvec3> raw_spacing, raw_origin;
  bool raw_big_endian = false;
  std::optional<std::uint64_t> raw_header_bytes;
  std::optional<int> component;

  // info
  std::string info_source;  // positional FILE|demo:NAME
  bool list_devices = false;

  // switching-report and bench: the words after the command, parsed by their own files
  std::vector<std::string> command_args;
};

// Parses argv[1..]. Every error is a usage error (the caller exits 2); the message is one line.
Result<CliOptions> parse_command_line(const std::vector<std::string>& args);

// Help text: the whole tool, or one command. Every flag states its default.
std::string help_text();
std::string render_help_text();
std::string info_help_text();

}  // namespace vkvol::cli
