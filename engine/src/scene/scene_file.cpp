#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <tuple>

#include "scene/json_util.h"
#include "scene/transfer_function_json.h"
#include "util/file_input.h"
#include "vkvol/presets.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"

namespace vkvol {

namespace {

using json_util::error_at;
using json_util::Json;
using json_util::Where;

std::string number_text(double v) {
  std::ostringstream ss;
  ss.precision(17);
  ss << v;
  return ss.str();
}

// Relative paths in a scene are relative to the scene file, not the working directory.
std::string resolve_path(const std::string& path, const std::string& base_dir) {
  if (base_dir.empty() || path.empty() || is_demo_source(path)) return path;
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

Result<glm::dvec3> get_nonzero_vec3(const Json& j, const Where& w) {
  VKVOL_ASSIGN(const glm::dvec3 v, json_util::get_vec<3>(j, w));
  if (!(glm::length(v) > 0.0)) return error_at(ErrorCode::InvalidArgument, w, "must not be the zero vector");
  return v;
}

Result<double> get_number_at_least(const Json& j, const Where& w, double lo, bool strict) {
  VKVOL_ASSIGN(const double v, json_util::get_number(j, w));
  if (strict ? !(v > lo) : !(v >= lo)) {
    return error_at(ErrorCode::InvalidArgument, w,
                    std::string("must be ") + (strict ? "> " : ">= ") + number_text(lo) + " (got " +
                        number_text(v) + ")");
  }
  return v;
}

Result<void> parse_raw(const Json& j, const Where& where, RawLayout& raw) {
  using namespace json_util;
  VKVOL_TRY(expect_object(j, where));
  VKVOL_TRY(check_keys(j, where, {"dims", "type", "spacing", "origin", "big_endian", "header_bytes"}));
  if (auto it = j.find("dims"); it != j.end()) {
    const Where w = where.key("dims");
    if (!it->is_array() || it->size() != 3) return error_at(ErrorCode::Parse, w, "must be an array of 3 integers");
    for (int a = 0; a < 3; ++a) {
      VKVOL_ASSIGN(raw.dims[a], get_int_in((*it)[static_cast<std::size_t>(a)],
                                           w.index(static_cast<std::size_t>(a)), 1, INT32_MAX));
    }
  }
  if (auto it = j.find("type"); it != j.end()) {
    const Where w = where.key("type");
    VKVOL_ASSIGN(raw.type, get_string(*it, w));
    bool known = false;
    std::string list;
    for (std::string_view t : raw_sample_types()) {
      known = known || raw.type == t;
      list += (list.empty() ? "" : " ") + std::string(t);
    }
    if (!known) {
      return error_at(ErrorCode::InvalidArgument, w,
                      "must be one of " + list + " (got \"" + util::printable(raw.type) + "\")");
    }
  }
  if (auto it = j.find("spacing"); it != j.end()) {
    const Where w = where.key("spacing");
    VKVOL_ASSIGN(raw.spacing, get_vec<3>(*it, w));
    for (int a = 0; a < 3; ++a) {
      if (!(raw.spacing[a] > 0.0)) {
        return error_at(ErrorCode::InvalidArgument, w.index(static_cast<std::size_t>(a)), "must be > 0");
      }
    }
  }
  if (auto it = j.find("origin"); it != j.end()) {
    VKVOL_ASSIGN(raw.origin, get_vec<3>(*it, where.key("origin")));
  }
  if (auto it = j.find("big_endian"); it != j.end()) {
    VKVOL_ASSIGN(raw.big_endian, get_bool(*it, where.key("big_endian")));
  }
  if (auto it = j.find("header_bytes"); it != j.end()) {
    const Where w = where.key("header_bytes");
    VKVOL_ASSIGN(const std::int64_t h, get_integer(*it, w));
    if (h < 0) return error_at(ErrorCode::InvalidArgument, w, "must be >= 0");
    raw.header_bytes = static_cast<std::uint64_t>(h);
  }
  return {};
}

Result<void> parse_volume(const Json& j, const Where& where, const std::string& base_dir, Scene& scene) {
  using namespace json_util;
  if (j.is_string()) {
    scene.volume = resolve_path(j.get<std::string>(), base_dir);
    if (scene.volume.empty()) return error_at(ErrorCode::InvalidArgument, where, "must not be empty");
    return {};
  }
  if (!j.is_object()) return error_at(ErrorCode::Parse, where, "must be a string or an object");
  VKVOL_TRY(check_keys(j, where, {"source", "component", "raw"}));
  const auto source = j.find("source");
  if (source == j.end()) return error_at(ErrorCode::Parse, where.key("source"), "is required");
  VKVOL_ASSIGN(const std::string s, get_string(*source, where.key("source")));
  if (s.empty()) return error_at(ErrorCode::InvalidArgument, where.key("source"), "must not be empty");
  scene.volume = resolve_path(s, base_dir);
  if (auto it = j.find("component"); it != j.end()) {
    VKVOL_ASSIGN(scene.load.component, get_int_in(*it, where.key("component"), -1, 1 << 20));
  }
  if (auto it = j.find("raw"); it != j.end()) VKVOL_TRY(parse_raw(*it, where.key("raw"), scene.load.raw));
  return {};
}

Result<void> parse_camera(const Json& j, const Where& where, CameraSpec& cam) {
  using namespace json_util;
  VKVOL_TRY(expect_object(j, where));
  VKVOL_TRY(check_keys(j, where, {"projection", "direction", "view", "position", "target", "up", "fov_deg",
                                  "ortho_height", "near", "far"}));
  if (auto it = j.find("projection"); it != j.end()) {
    const Where w = where.key("projection");
    VKVOL_ASSIGN(const std::string p, get_string(*it, w));
    if (p == "perspective") {
      cam.projection = Projection::Perspective;
    } else if (p == "orthographic") {
      cam.projection = Projection::Orthographic;
    } else {
      return error_at(ErrorCode::InvalidArgument, w,
                      "must be \"perspective\" or \"orthographic\" (got \"" + p + "\")");
    }
  }
  if (auto it = j.find("direction"); it != j.end()) {
    VKVOL_ASSIGN(cam.direction, get_nonzero_vec3(*it, where.key("direction")));
  }
  if (auto it = j.find("view"); it != j.end()) {
    const Where w = where.key("view");
    VKVOL_ASSIGN(const std::string name, get_string(*it, w));
    auto v = parse_view(name);
    if (!v.ok()) return error_at(ErrorCode::InvalidArgument, w, v.error().message);
    cam.view = *v;
  }
  if (auto it = j.find("position"); it != j.end()) {
    VKVOL_ASSIGN(cam.position, get_vec<3>(*it, where.key("position")));
  }
  if (auto it = j.find("target"); it != j.end()) {
    VKVOL_ASSIGN(cam.target, get_vec<3>(*it, where.key("target")));
  }
  if (cam.position && cam.target && !(glm::length(*cam.position - *cam.target) > 0.0)) {
    return error_at(ErrorCode::InvalidArgument, where.key("target"), "must differ from camera.position");
  }
  if (auto it = j.find("up"); it != j.end()) {
    VKVOL_ASSIGN(cam.up, get_nonzero_vec3(*it, where.key("up")));
  }
  if (auto it = j.find("fov_deg"); it != j.end()) {
    const Where w = where.key("fov_deg");
    VKVOL_ASSIGN(cam.fov_y_deg, get_number(*it, w));
    if (!(cam.fov_y_deg > 0.0 && cam.fov_y_deg < 180.0)) {
      return error_at(ErrorCode::InvalidArgument, w,
                      "must be in (0, 180) degrees (got " + number_text(cam.fov_y_deg) + ")");
    }
  }
  if (auto it = j.find("ortho_height"); it != j.end()) {
    VKVOL_ASSIGN(cam.ortho_height, get_number_at_least(*it, where.key("ortho_height"), 0.0, true));
  }
  if (auto it = j.find("near"); it != j.end()) {
    VKVOL_ASSIGN(cam.near_plane, get_number_at_least(*it, where.key("near"), 0.0, false));
  }
  if (auto it = j.find("far"); it != j.end()) {
    VKVOL_ASSIGN(cam.far_plane, get_number_at_least(*it, where.key("far"), 0.0, false));
  }
  if (cam.near_plane > 0.0 && cam.far_plane > 0.0 && !(cam.far_plane > cam.near_plane)) {
    return error_at(ErrorCode::InvalidArgument, where.key("far"), "must be greater than camera.near");
  }
  return {};
}

Result<void> parse_lights(const Json& j, const Where& where, std::vector<Light>& lights) {
  using namespace json_util;
  if (!j.is_array()) return error_at(ErrorCode::Parse, where, "must be an array");
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& lj = j[i];
    const Where w = where.index(i);
    VKVOL_TRY(expect_object(lj, w));
    VKVOL_TRY(check_keys(lj, w, {"type", "space", "direction", "position", "color", "intensity"}));
    Light light;
    if (auto it = lj.find("type"); it != lj.end()) {
      VKVOL_ASSIGN(const std::string t, get_string(*it, w.key("type")));
      if (t == "directional") {
        light.type = LightType::Directional;
      } else if (t == "point") {
        light.type = LightType::Point;
      } else {
        return error_at(ErrorCode::InvalidArgument, w.key("type"),
                        "must be \"directional\" or \"point\" (got \"" + t + "\")");
      }
    }
    if (auto it = lj.find("space"); it != lj.end()) {
      VKVOL_ASSIGN(const std::string space, get_string(*it, w.key("space")));
      if (space == "world") {
        light.space = LightSpace::World;
      } else if (space == "camera") {
        light.space = LightSpace::Camera;
      } else {
        return error_at(ErrorCode::InvalidArgument, w.key("space"),
                        "must be \"world\" or \"camera\" (got \"" + space + "\")");
      }
    }
    if (auto it = lj.find("direction"); it != lj.end()) {
      VKVOL_ASSIGN(light.direction, get_nonzero_vec3(*it, w.key("direction")));
    }
    if (auto it = lj.find("position"); it != lj.end()) {
      VKVOL_ASSIGN(light.position, get_vec<3>(*it, w.key("position")));
    }
    if (auto it = lj.find("color"); it != lj.end()) {
      VKVOL_ASSIGN(light.color, get_vec<3>(*it, w.key("color")));
      for (int c = 0; c < 3; ++c) {
        if (light.color[c] < 0.0) {
          return error_at(ErrorCode::InvalidArgument, w.key("color").index(static_cast<std::size_t>(c)),
                          "must be >= 0");
        }
      }
    }
    if (auto it = lj.find("intensity"); it != lj.end()) {
      VKVOL_ASSIGN(light.intensity, get_number_at_least(*it, w.key("intensity"), 0.0, false));
    }
    lights.push_back(light);
  }
  return {};
}

Result<void> parse_background(const Json& j, const Where& where, glm::dvec4& background) {
  VKVOL_ASSIGN(background, json_util::get_vec<4>(j, where));
  for (int c = 0; c < 4; ++c) {
    const Where w = where.index(static_cast<std::size_t>(c));
    if (background[c] < 0.0) return error_at(ErrorCode::InvalidArgument, w, "must be >= 0");
    if (c == 3 && background[c] > 1.0) return error_at(ErrorCode::InvalidArgument, w, "(alpha) must be <= 1");
  }
  return {};
}

}  // namespace

namespace {

struct ViewName {
  View view;
  const char* name;
};
constexpr ViewName kViews[] = {{View::Anterior, "anterior"}, {View::Posterior, "posterior"}, {View::Left, "left"},
                               {View::Right, "right"},       {View::Superior, "superior"},   {View::Inferior, "inferior"},
                               {View::PlusX, "+x"},          {View::MinusX, "-x"},           {View::PlusY, "+y"},
                               {View::MinusY, "-y"},         {View::PlusZ, "+z"},            {View::MinusZ, "-z"}};

// The direction a named view looks along and its up.
std::pair<glm::dvec3, glm::dvec3> view_axes(View view, const AnatomicalFrame& a) {
  const glm::dvec3 anterior = -a.posterior;
  switch (view) {
    case View::Anterior: return {a.posterior, a.superior};  // in front of the face, looking back
    case View::Posterior: return {anterior, a.superior};
    case View::Left: return {-a.left, a.superior};  // at the patient's left, looking right
    case View::Right: return {a.left, a.superior};
    case View::Superior: return {-a.superior, anterior};  // from above, the face up in the image
    case View::Inferior: return {a.superior, anterior};
    case View::PlusX: return {{-1, 0, 0}, {0, 0, 1}};
    case View::MinusX: return {{1, 0, 0}, {0, 0, 1}};
    case View::PlusY: return {{0, -1, 0}, {0, 0, 1}};
    case View::MinusY: return {{0, 1, 0}, {0, 0, 1}};
    case View::PlusZ: return {{0, 0, -1}, {0, 1, 0}};
    case View::MinusZ: return {{0, 0, 1}, {0, 1, 0}};
  }
  return {CameraSpec::default_direction(), {0, 1, 0}};
}

}  // namespace

Result<View> parse_view(std::string_view name) {
  for (const ViewName& v : kViews)
    if (name == v.name) return v.view;
  std::string names;
  for (const ViewName& v : kViews) names += (names.empty() ? "" : ", ") + std::string(v.name);
  return make_error(ErrorCode::InvalidArgument, "unknown view '" + printable(name) + "' (views: " + names + ")");
}

const char* to_string(View view) {
  for (const ViewName& v : kViews)
    if (view == v.view) return v.name;
  return "unknown";
}

bool is_anatomical(View view) { return int(view) <= int(View::Inferior); }

Result<Camera> CameraSpec::resolve(const Box& box, double aspect, const std::optional<AnatomicalFrame>& anatomy) const {
  const bool explicit_view = position.has_value();
  glm::dvec3 view_dir = default_direction(), view_up{0.0, 1.0, 0.0};
  // An oriented volume is seen from the front unless the scene says otherwise.
  std::optional<View> named = view;
  if (!named && !explicit_view && !direction && anatomy) named = View::Anterior;
  if (explicit_view) {
    const glm::dvec3 to_target = target.value_or(box.center()) - *position;
    if (glm::length(to_target) > 0.0) view_dir = to_target;
  } else if (direction) {
    view_dir = *direction;
  } else if (named) {
    if (is_anatomical(*named) && !anatomy)
      return make_error(ErrorCode::InvalidArgument,
                        std::string("view '") + to_string(*named) +
                            "' needs an oriented volume, and this one's format gives no patient orientation; use "
                            "+x, -x, +y, -y, +z or -z");
    std::tie(view_dir, view_up) = view_axes(*named, anatomy.value_or(AnatomicalFrame{}));
  }
  if (!(glm::length(view_dir) > 0.0)) view_dir = default_direction();

  // Fitting gives the framing (distance, ortho height) even for an explicit look-at.
  Camera camera = Camera::fit(box, glm::normalize(view_dir), projection, aspect, fov_y_deg);
  if (explicit_view) {
    camera.position = *position;
    camera.target = target.value_or(box.center());
  } else if (target) {
    // Fitted distance and direction, aimed at the given point instead of the box centre.
    const glm::dvec3 shift = *target - camera.target;
    camera.position += shift;
    camera.target += shift;
  }
  camera.projection = projection;
  camera.fov_y_deg = fov_y_deg;
  // Keep the fitted up unless the wanted one is more than ~1° away from the view axis.
  const glm::dvec3 d = camera.target - camera.position;
  const glm::dvec3 wanted_up = up.value_or(view_up);
  if (glm::length(glm::cross(glm::normalize(wanted_up), glm::normalize(d))) > 0.0175) camera.up = wanted_up;
  if (ortho_height) camera.ortho_height = *ortho_height;
  if (near_plane > 0.0) camera.near_plane = near_plane;
  if (far_plane > 0.0) camera.far_plane = far_plane;
  return camera;
}

RenderSettings scene_render_defaults() {
  RenderSettings r;
  r.technique = Technique::HalfAngle;
  r.precision = Precision::Auto;
  r.preintegration = Preintegration::Auto;
  return r;
}

Result<ResolvedScene> resolve_scene(const Scene& scene, const Volume& volume) {
  return resolve_scene(scene, VolumeView(volume), volume.histogram());
}

Result<ResolvedScene> resolve_scene(const Scene& scene, const VolumeView& volume, const Histogram& histogram) {
  VKVOL_TRY(volume.validate());
  VolumeFacts facts;
  facts.bounds = volume.bounds();
  facts.origin = volume.origin;
  facts.spacing = volume.spacing;
  facts.anatomy = volume.anatomy;
  facts.histogram = &histogram;
  facts.visible_bounds = [&](const TransferFunction& tf) { return visible_bounds(volume, tf); };
  return resolve_scene(scene, facts);
}

bool scene_needs_histogram(const Scene& scene) { return !scene.transfer_function || scene.window_level.has_value(); }

Result<ResolvedScene> resolve_scene(const Scene& scene, const VolumeFacts& volume) {
  if (scene_needs_histogram(scene) && !volume.histogram)
    return make_error(ErrorCode::InvalidArgument,
                      "resolve_scene: the scene's transfer function comes from the data, but its histogram is not given");
  const Histogram* histogram = volume.histogram;  // set wherever it is read (checked above)
  ResolvedScene r;
  if (scene.transfer_function) {
    r.tf = *scene.transfer_function;
    r.tf_source = "the scene's transfer function";
  } else if (!scene.preset.empty()) {
    VKVOL_ASSIGN(r.tf, make_preset(scene.preset, *histogram, volume.spacing));
    r.tf_source = "preset " + scene.preset;
  } else {
    DefaultTransfer d = default_transfer_function(*histogram, volume.spacing);
    r.tf = std::move(d.tf);
    r.tf_source = "default " + d.preset + ": " + d.reason;
  }
  if (scene.window_level) {
    VKVOL_ASSIGN(r.tf, r.tf.windowed(scene.window_level->x, scene.window_level->y, histogram->value_min(),
                                     histogram->value_max()));
    r.tf_source += ", window " + number_text(scene.window_level->x) + " at level " + number_text(scene.window_level->y);
  }
  if (scene.indirect_model && *scene.indirect_model != r.tf.indirect.model) {
    r.tf.indirect.model = *scene.indirect_model;
    r.tf_source += r.tf.indirect.model == IndirectModel::Physical ? ", physical indirect light" : ", Kniss indirect light";
  }
  if (scene.surface) {
    r.tf.surface = *scene.surface;
    r.tf_source += ", surface weight " + util::short_number(scene.surface->weight);
  }
  VKVOL_TRY(r.tf.validate());
  r.settings = scene.render;
  if (scene.crop_voxels) {
    if (scene.render.crop)
      return make_error(ErrorCode::InvalidArgument, "give the crop box once: in world units or in voxels, not both");
    const auto world = [&](glm::dvec3 index) { return volume.origin + index * volume.spacing; };
    r.settings.crop = CropBox{world(scene.crop_voxels->min), world(scene.crop_voxels->max)};
  }
  VKVOL_TRY(r.settings.validate());
  const double aspect = double(scene.render.width) / double(scene.render.height);
  // The camera frames what shows: the visible box, within the crop box when there is one (clip
  // planes leave the framing alone, so moving one does not move the camera).
  Box framed = volume.visible_bounds ? volume.visible_bounds(r.tf) : volume.bounds;
  if (r.settings.crop) {
    const Box cut{glm::max(framed.min, r.settings.crop->min), glm::min(framed.max, r.settings.crop->max)};
    if (glm::all(glm::lessThan(cut.min, cut.max))) framed = cut;
  }
  VKVOL_ASSIGN(r.camera, scene.camera.resolve(framed, aspect, volume.anatomy));
  r.lights = scene.lights;
  if (r.lights.empty() && is_lit(scene.render.technique)) r.lights.push_back(camera_key_light());
  return r;
}

namespace {

// [x0, x1, y0, y1, z0, z1] with each min below its max.
Result<CropBox> parse_crop(const json_util::Json& j, const json_util::Where& w) {
  if (!j.is_array() || j.size() != 6) return json_util::error_at(ErrorCode::Parse, w, "must be [x0, x1, y0, y1, z0, z1]");
  double v[6];
  for (std::size_t i = 0; i < 6; ++i) {
    VKVOL_ASSIGN(v[i], json_util::get_number(j[i], w.index(i)));
  }
  CropBox box{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}};
  for (int a = 0; a < 3; ++a)
    if (!(box.min[a] < box.max[a]))
      return json_util::error_at(ErrorCode::InvalidArgument, w,
                                 std::string("needs min < max on every axis (") + "xyz"[a] + ": " +
                                     number_text(box.min[a]) + " .. " + number_text(box.max[a]) + ")");
  return box;
}

}  // namespace

Result<Scene> parse_scene_json(std::string_view text, std::string_view source,
                               const std::string& base_dir) {
  using namespace json_util;
  VKVOL_ASSIGN(const Json j, parse_text(text, source));
  if (!j.is_object()) return make_error(ErrorCode::Parse, std::string(source) + ": a scene must be a JSON object");
  const Where root{source, ""};
  VKVOL_TRY(check_keys(j, root, {"volume", "transfer_function", "window_level", "camera", "lights", "technique", "slices",
                                 "sample_distance", "image", "background", "precision", "preintegration", "output",
                                 "exr_pixel_type", "termination_opacity", "crop", "crop_voxels", "clip_planes",
                                 "supersample", "phase_g"}));
  Scene scene;
  if (auto it = j.find("volume"); it != j.end()) VKVOL_TRY(parse_volume(*it, root.key("volume"), base_dir, scene));
  if (auto it = j.find("transfer_function"); it != j.end()) {
    const Where w = root.key("transfer_function");
    if (it->is_string()) {
      const std::string name = it->get<std::string>();
      const std::string path = resolve_path(name, base_dir);
      if (path.empty()) return error_at(ErrorCode::InvalidArgument, w, "must not be empty");
      std::error_code ec;
      if (find_preset(name) && !std::filesystem::exists(path, ec)) {
        scene.preset = name;
      } else {
        VKVOL_ASSIGN(scene.transfer_function, TransferFunction::load(path, &scene.warnings));
      }
    } else if (it->is_object()) {
      VKVOL_ASSIGN(scene.transfer_function, transfer_function_from_json(*it, w));
    } else {
      return error_at(ErrorCode::Parse, w, "must be an object or a file path");
    }
  }
  if (auto it = j.find("window_level"); it != j.end()) {
    const Where w = root.key("window_level");
    VKVOL_ASSIGN(const glm::dvec2 wl, get_vec<2>(*it, w));
    if (!(wl.x > 0.0)) return error_at(ErrorCode::InvalidArgument, w.index(0), "(the window) must be > 0");
    scene.window_level = wl;
  }
  if (auto it = j.find("camera"); it != j.end()) VKVOL_TRY(parse_camera(*it, root.key("camera"), scene.camera));
  if (auto it = j.find("lights"); it != j.end()) VKVOL_TRY(parse_lights(*it, root.key("lights"), scene.lights));
  if (auto it = j.find("technique"); it != j.end()) {
    const Where w = root.key("technique");
    VKVOL_ASSIGN(const std::string name, get_string(*it, w));
    auto t = parse_technique(name);
    if (!t.ok()) return error_at(ErrorCode::InvalidArgument, w, t.error().message);
    scene.render.technique = *t;
  }
  if (auto it = j.find("supersample"); it != j.end()) {
    VKVOL_ASSIGN(scene.render.supersample,
                 get_int_in(*it, root.key("supersample"), 1, RenderSettings::kMaxSupersample));
  }
  if (auto it = j.find("phase_g"); it != j.end()) {
    const Where w = root.key("phase_g");
    VKVOL_ASSIGN(scene.render.phase_g, get_number(*it, w));
    if (!(scene.render.phase_g > -1.0 && scene.render.phase_g < 1.0))
      return error_at(ErrorCode::InvalidArgument, w, "must be in (-1, 1)");
  }
  if (auto it = j.find("slices"); it != j.end()) {
    VKVOL_ASSIGN(scene.render.slices, get_int_in(*it, root.key("slices"), 1, RenderSettings::kMaxSlices));
  }
  if (auto it = j.find("sample_distance"); it != j.end()) {
    VKVOL_ASSIGN(scene.render.sample_distance_world,
                 get_number_at_least(*it, root.key("sample_distance"), 0.0, false));
  }
  if (auto it = j.find("image"); it != j.end()) {
    const Where w = root.key("image");
    VKVOL_TRY(expect_object(*it, w));
    VKVOL_TRY(check_keys(*it, w, {"width", "height"}));
    if (auto wi = it->find("width"); wi != it->end()) {
      VKVOL_ASSIGN(scene.render.width, get_int_in(*wi, w.key("width"), 1, RenderSettings::kMaxImageSize));
    }
    if (auto hi = it->find("height"); hi != it->end()) {
      VKVOL_ASSIGN(scene.render.height, get_int_in(*hi, w.key("height"), 1, RenderSettings::kMaxImageSize));
    }
  }
  if (auto it = j.find("background"); it != j.end()) {
    VKVOL_TRY(parse_background(*it, root.key("background"), scene.render.background));
  }
  if (auto it = j.find("precision"); it != j.end()) {
    const Where w = root.key("precision");
    VKVOL_ASSIGN(const std::string name, get_string(*it, w));
    auto p = parse_precision(name);
    if (!p.ok()) return error_at(ErrorCode::InvalidArgument, w, p.error().message);
    scene.render.precision = *p;
  }
  if (auto it = j.find("preintegration"); it != j.end()) {
    const Where w = root.key("preintegration");
    VKVOL_ASSIGN(const std::string name, get_string(*it, w));
    auto p = parse_preintegration(name);
    if (!p.ok()) return error_at(ErrorCode::InvalidArgument, w, p.error().message);
    scene.render.preintegration = *p;
  }
  if (auto it = j.find("termination_opacity"); it != j.end()) {
    const Where w = root.key("termination_opacity");
    VKVOL_ASSIGN(const double a, get_number(*it, w));
    if (!(a > 0.0 && a <= 1.0)) return error_at(ErrorCode::InvalidArgument, w, "must be in (0, 1] (got " + number_text(a) + ")");
    scene.render.termination_opacity = a;
  }
  for (const char* key : {"crop", "crop_voxels"}) {
    if (auto it = j.find(key); it != j.end()) {
      const Where w = root.key(key);
      VKVOL_ASSIGN(const CropBox box, parse_crop(*it, w));
      (std::string(key) == "crop" ? scene.render.crop : scene.crop_voxels) = box;
    }
  }
  if (scene.render.crop && scene.crop_voxels)
    return error_at(ErrorCode::InvalidArgument, root.key("crop_voxels"), "and \"crop\" are one crop box: give one");
  if (auto it = j.find("clip_planes"); it != j.end()) {
    const Where w = root.key("clip_planes");
    if (!it->is_array()) return error_at(ErrorCode::Parse, w, "must be an array of [nx, ny, nz, d]");
    if (it->size() > std::size_t(RenderSettings::kMaxClipPlanes))
      return error_at(ErrorCode::InvalidArgument, w,
                      "holds at most " + std::to_string(RenderSettings::kMaxClipPlanes) + " planes");
    for (std::size_t i = 0; i < it->size(); ++i) {
      VKVOL_ASSIGN(const glm::dvec4 p, get_vec<4>((*it)[i], w.index(i)));
      if (!(glm::length(glm::dvec3(p)) > 0.0))
        return error_at(ErrorCode::InvalidArgument, w.index(i), "needs a non-zero normal");
      scene.render.clip_planes.push_back({glm::dvec3(p), p.w});
    }
  }
  if (auto it = j.find("output"); it != j.end()) {
    VKVOL_ASSIGN(const std::string out, get_string(*it, root.key("output")));
    scene.output = resolve_path(out, base_dir);
  }
  if (auto it = j.find("exr_pixel_type"); it != j.end()) {
    const Where w = root.key("exr_pixel_type");
    VKVOL_ASSIGN(const std::string t, get_string(*it, w));
    if (t == "float") {
      scene.exr_float = true;
    } else if (t != "half") {
      return error_at(ErrorCode::InvalidArgument, w, "must be \"half\" or \"float\" (got \"" + t + "\")");
    }
  }
  return scene;
}

Result<Scene> load_scene_file(const std::string& path) {
  VKVOL_ASSIGN(const std::string text, util::read_text_file(path, "scene file"));
  return parse_scene_json(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace vkvol
