#include "view/view_controller.h"

#include <algorithm>
#include <cmath>

namespace vkvol::cli::view {
namespace {

// Rodrigues' rotation of v about the unit axis by `angle` radians.
glm::dvec3 rotate(glm::dvec3 v, glm::dvec3 axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

struct Frame {
  glm::dvec3 forward, right, up;
};
Frame camera_frame(const Camera& c) {
  Frame f;
  f.forward = glm::normalize(c.target - c.position);
  f.right = glm::normalize(glm::cross(f.forward, c.up));
  f.up = glm::cross(f.right, f.forward);
  return f;
}

// World units per pixel at the target's depth, for panning and moving a point light.
double world_per_pixel(const Camera& c, int height) {
  const double view_height = c.projection == Projection::Orthographic
                                 ? c.ortho_height
                                 : 2.0 * glm::length(c.target - c.position) * std::tan(glm::radians(c.fov_y_deg) / 2.0);
  return view_height / double(std::max(height, 1));
}

}  // namespace

View view_for_key(int key, bool oriented) {
  static constexpr View kAnatomical[] = {View::Anterior, View::Posterior, View::Left,
                                         View::Right,    View::Superior,  View::Inferior};
  static constexpr View kBox[] = {View::PlusX, View::MinusX, View::PlusY, View::MinusY, View::PlusZ, View::MinusZ};
  const std::size_t i = std::size_t(std::clamp(key, 1, 6) - 1);
  return oriented ? kAnatomical[i] : kBox[i];
}

ViewController::ViewController(ViewState initial, std::function<Result<Camera>(View, const Camera&)> camera_for_view,
                               std::function<Camera(const Camera&, double)> canonical, bool oriented,
                               std::function<Result<TransferFunction>(const std::string&)> preset)
    : initial_(std::move(initial)),
      state_(initial_),
      camera_for_view_(std::move(camera_for_view)),
      canonical_(std::move(canonical)),
      oriented_(oriented),
      preset_(std::move(preset)) {}

std::string ViewController::edit(const InputEvent& e, Effect& effect) {
  TransferFunction& tf = state_.tf;
  std::vector<ControlPoint>& pts = tf.points;
  RenderSettings& s = state_.settings;
  const auto point_index = [&]() -> bool { return e.index >= 0 && std::size_t(e.index) < pts.size(); };
  const auto unit = [](glm::dvec3 c) { return glm::clamp(c, glm::dvec3(0.0), glm::dvec3(1.0)); };
  const std::string& w = e.what;
  if (w == "tf-point" || w == "tf-color" || w == "tf-transport" || w == "tf-remove") {
    if (!point_index()) return "no control point " + std::to_string(e.index) + " (there are " + std::to_string(pts.size()) + ")";
    ControlPoint& p = pts[std::size_t(e.index)];
    if (w == "tf-point") {
      // A point moves between its neighbours: the function stays sorted.
      const double lo = e.index > 0 ? pts[std::size_t(e.index) - 1].value : -1e300;
      const double hi = std::size_t(e.index) + 1 < pts.size() ? pts[std::size_t(e.index) + 1].value : 1e300;
      p.value = std::clamp(e.value, lo, hi);
      p.alpha = std::clamp(e.alpha, 0.0, 1.0);
    } else if (w == "tf-color") {
      p.color = unit(e.color);
    } else if (w == "tf-transport") {
      p.transport = unit(e.color);
    } else {
      if (pts.size() <= 2) return "a transfer function keeps at least two points";
      pts.erase(pts.begin() + e.index);
    }
  } else if (w == "tf-add") {
    // The new point takes the colour (and transport) the function has there.
    const auto after = std::upper_bound(pts.begin(), pts.end(), e.value,
                                        [](double v, const ControlPoint& p) { return v < p.value; });
    ControlPoint p;
    p.value = e.value;
    p.alpha = std::clamp(e.alpha, 0.0, 1.0);
    if (pts.empty()) {
      // Nothing to take a colour from: the default white.
    } else if (after == pts.begin() || after == pts.end()) {
      const ControlPoint& nearest = after == pts.begin() ? pts.front() : pts.back();
      p.color = nearest.color;
      p.transport = nearest.transport;
    } else {
      const ControlPoint &a = *(after - 1), &b = *after;
      const double f = b.value > a.value ? (e.value - a.value) / (b.value - a.value) : 0.0;
      p.color = glm::mix(a.color, b.color, f);
      if (a.transport || b.transport)
        p.transport = glm::mix(a.transport.value_or(glm::dvec3(1.0 - a.alpha)), b.transport.value_or(glm::dvec3(1.0 - b.alpha)), f);
    }
    pts.insert(after, p);
  } else if (w == "tf-preset") {
    if (!preset_) return "no presets here";
    auto made = preset_(e.name);
    if (!made.ok()) return made.error().message;
    tf = *made;
  } else if (w == "tf-save") {
    effect.save_tf = e.name;
  } else if (w == "light-color" || w == "light-intensity") {
    if (state_.lights.empty()) return "there is no light (a lit technique has one)";
    Light& l = state_.lights.front();
    if (w == "light-color") l.color = unit(e.color);
    else l.intensity = std::clamp(e.value, 0.0, 1e6);
  } else if (w == "phase-g") {
    s.phase_g = std::clamp(e.value, -0.99, 0.99);
  } else if (w == "blur-angle") {
    if (tf.indirect.model == IndirectModel::Physical) return "the physical model derives its blur from the medium";
    tf.indirect.blur_angle_deg = std::clamp(e.value, 0.0, 179.0);
  } else if (w == "indirect-model") {
    if (e.name != "kniss" && e.name != "physical") return "the indirect model is kniss or physical, not " + e.name;
    tf.indirect = IndirectLight{};  // the physical model takes no hand-set blur
    tf.indirect.model = e.name == "physical" ? IndirectModel::Physical : IndirectModel::Kniss;
  } else if (w == "surface-weight") {
    tf.surface.weight = std::clamp(e.value, 0.0, 1.0);
  } else if (w == "clip-add") {
    if (int(s.clip_planes.size()) >= RenderSettings::kMaxClipPlanes)
      return "at most " + std::to_string(RenderSettings::kMaxClipPlanes) + " clip planes";
    // Through the target, keeping the far side: the near half is cut away, the inside shows.
    const glm::dvec3 n = state_.camera.view_dir();
    s.clip_planes.push_back({n, -glm::dot(n, state_.camera.target)});
  } else if (w == "clip-offset" || w == "clip-remove") {
    if (e.index < 0 || std::size_t(e.index) >= s.clip_planes.size()) return "no clip plane " + std::to_string(e.index);
    if (w == "clip-offset") s.clip_planes[std::size_t(e.index)].offset = e.value;
    else s.clip_planes.erase(s.clip_planes.begin() + e.index);
  } else {
    return "unknown edit " + w;
  }
  effect.message = w;
  return "";
}

void ViewController::canonicalise() {
  state_.camera = canonical_(state_.camera, double(state_.settings.width) / double(state_.settings.height));
}

// Dragging right turns the volume right (the eye goes left around it), dragging down tilts its
// top towards the viewer (the eye goes up). The up vector turns with the eye, so there is no pole.
void ViewController::orbit(double dx, double dy) {
  Camera& c = state_.camera;
  const Frame f = camera_frame(c);
  // The same rate on both axes, so a diagonal drag turns along the diagonal.
  const double w = double(state_.settings.width);
  const double yaw = -dx / w * kTurnPerWidth, pitch = -dy / w * kTurnPerWidth;
  glm::dvec3 offset = c.position - c.target;
  glm::dvec3 up = f.up;
  offset = rotate(offset, f.up, yaw);
  const glm::dvec3 right = rotate(f.right, f.up, yaw);
  offset = rotate(offset, right, pitch);
  up = rotate(up, right, pitch);
  c.position = c.target + offset;
  c.up = up;
}

// A directional light turns as if dragged on a sphere around the volume, about the view's up and
// right axes; a point light moves in the plane through it parallel to the image.
void ViewController::turn_light(double dx, double dy) {
  if (state_.lights.empty()) return;
  Light& l = state_.lights.front();
  const Frame f = camera_frame(state_.camera);
  const bool camera_space = l.space == LightSpace::Camera;
  const glm::dvec3 up = camera_space ? glm::dvec3(0, 1, 0) : f.up;
  const glm::dvec3 right = camera_space ? glm::dvec3(1, 0, 0) : f.right;
  const double w = double(state_.settings.width);
  if (l.type == LightType::Directional) {
    glm::dvec3 d = rotate(l.direction, up, dx / w * kTurnPerWidth);
    d = rotate(d, right, dy / w * kTurnPerWidth);
    l.direction = d;
  } else {
    const double s = world_per_pixel(state_.camera, state_.settings.height);
    l.position += (right * dx - up * dy) * s;
  }
}

void ViewController::pan(double dx, double dy) {
  Camera& c = state_.camera;
  const Frame f = camera_frame(c);
  const glm::dvec3 shift = (-f.right * dx + f.up * dy) * world_per_pixel(c, state_.settings.height);
  c.position += shift;
  c.target += shift;
}

void ViewController::zoom(double factor) {
  Camera& c = state_.camera;
  if (c.projection == Projection::Orthographic) {
    c.ortho_height *= factor;
    return;
  }
  c.position = c.target + (c.position - c.target) * factor;
}

Effect ViewController::apply(const InputEvent& e) {
  Effect effect;
  const ViewState before = state_;
  switch (e.type) {
    case InputEvent::Type::Press:
      dragging_ = e.button;
      light_drag_ = e.shift && e.button == Button::Left;
      last_x_ = e.x;
      last_y_ = e.y;
      break;
    case InputEvent::Type::Release:
      if (dragging_ == e.button) dragging_.reset();
      break;
    case InputEvent::Type::Move: {
      const double dx = e.x - last_x_, dy = e.y - last_y_;
      last_x_ = e.x;
      last_y_ = e.y;
      if (!dragging_ || (dx == 0.0 && dy == 0.0)) break;
      if (*dragging_ == Button::Left && light_drag_) {
        turn_light(dx, dy);
        effect.message = "light";
      } else if (*dragging_ == Button::Left) {
        orbit(dx, dy);
      } else if (*dragging_ == Button::Middle) {
        pan(dx, dy);
      } else {
        zoom(std::exp(2.0 * dy / double(state_.settings.height)));
      }
      break;
    }
    case InputEvent::Type::Scroll:
      zoom(std::pow(kZoomPerStep, e.scroll));
      break;
    case InputEvent::Type::Resize:
      state_.settings.width = e.width;
      state_.settings.height = e.height;
      effect.message = "window " + std::to_string(e.width) + "x" + std::to_string(e.height);
      break;
    case InputEvent::Type::Minimize: effect.minimized = true; break;
    case InputEvent::Type::Restore: effect.minimized = false; break;
    case InputEvent::Type::Close: effect.quit = true; break;
    case InputEvent::Type::Edit: {
      const ViewState kept = state_;
      if (std::string refused = edit(e, effect); !refused.empty()) {
        state_ = kept;
        effect.refused = e.what + ": " + refused;
      } else if (auto valid = state_.tf.validate(); !valid.ok()) {
        state_ = kept;
        effect.refused = e.what + ": " + valid.error().message;
      }
      break;
    }
    case InputEvent::Type::Key: {
      const std::string& k = e.key;
      RenderSettings& s = state_.settings;
      if (k.size() == 1 && k[0] >= '1' && k[0] <= '6') {
        const View v = view_for_key(k[0] - '0', oriented_);
        auto camera = camera_for_view_(v, state_.camera);
        if (camera.ok()) state_.camera = *camera;
        effect.message = std::string("view ") + to_string(v);
      } else if (k == "t") {
        const auto all = all_techniques();
        const auto at = std::find(all.begin(), all.end(), s.technique);
        s.technique = at == all.end() || at + 1 == all.end() ? all.front() : *(at + 1);
        // A lit technique without a light gets the default key light, as a scene without one does.
        if (is_lit(s.technique) && state_.lights.empty()) state_.lights.push_back(camera_key_light());
        effect.message = std::string("technique ") + to_string(s.technique);
      } else if (k == "p") {
        static constexpr Precision kCycle[] = {Precision::Auto, Precision::Float16, Precision::Float32,
                                               Precision::Unorm8};
        int at = 0;
        while (at < 4 && kCycle[at] != s.precision) ++at;
        s.precision = kCycle[(at + 1) % 4];
        effect.message = std::string("precision ") + to_string(s.precision);
      } else if (k == "+" || k == "-") {
        s.sample_distance_world = 0.0;  // the slice count governs from here on
        const double n = k == "+" ? std::ceil(s.slices * kSliceStep) : std::floor(s.slices / kSliceStep);
        s.slices = int(std::clamp(n, double(kMinSlices), double(RenderSettings::kMaxSlices)));
        effect.message = std::to_string(s.slices) + " slices";
      } else if (k == "s") {
        effect.screenshot = true;
      } else if (k == "r") {
        // Back to the start, at the window's current size.
        const int w = s.width, h = s.height;
        state_ = initial_;
        state_.settings.width = w;
        state_.settings.height = h;
        effect.message = "reset";
      } else if (k == "q") {
        effect.quit = true;
      } else if (k == "h") {
        effect.toggle_panel = true;
      }
      break;
    }
  }
  if (!(state_ == before)) canonicalise();
  effect.changed = !(state_ == before);
  return effect;
}

}  // namespace vkvol::cli::view
