#include "view/viewer.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "exit_status.h"
#include "measures.h"
#include "plan_report.h"
#include "view/input_events.h"
#include "view/panel.h"
#include "view/view_controller.h"
#include "view/window.h"
#include "vkvol/diagnostics.h"
#include "vkvol/engine.h"
#include "vkvol/image.h"
#include "vkvol/output.h"
#include "vkvol/presets.h"

namespace vkvol::cli {
namespace {

namespace fs = std::filesystem;
using view::InputEvent;

// The frame shown while input moves: fewer slices, a smaller image (and light buffer) scaled up to
// the window, or both.
struct Reduction {
  int slices = 0;     // 0: the full frame's
  int downscale = 1;  // image and light buffer sides divided by this
};

RenderSettings reduced(RenderSettings s, const Reduction& r) {
  if (r.slices > 0 && r.slices < s.slices) {
    s.slices = r.slices;
    s.sample_distance_world = 0.0;
  }
  if (r.downscale > 1) {
    s.width = std::max(1, s.width / r.downscale);
    s.height = std::max(1, s.height / r.downscale);
    s.light_buffer_width = s.light_buffer_width > 0 ? std::max(1, s.light_buffer_width / r.downscale) : 0;
    s.light_buffer_height = s.light_buffer_height > 0 ? std::max(1, s.light_buffer_height / r.downscale) : 0;
  }
  return s;
}

// The shortest text that reads back as the same double, so a printed command line reproduces a
// camera to the last bit.
std::string exact(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}
std::string exact(glm::dvec3 v) { return exact(v.x) + "," + exact(v.y) + "," + exact(v.z); }

// `image` scaled to width x height by bilinear interpolation between pixel centres, clamped at the
// edges: what a linear blit to the window shows of a reduced frame.
Image upscaled(const Image& image, int width, int height) {
  if (image.width == width && image.height == height) return image;
  Image out(width, height);
  const auto at = [&](int x, int y) { return image.pixel(std::clamp(x, 0, image.width - 1), std::clamp(y, 0, image.height - 1)); };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double u = (x + 0.5) * image.width / width - 0.5, v = (y + 0.5) * image.height / height - 0.5;
      const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
      const float fx = float(u - x0), fy = float(v - y0);
      const glm::vec4 top = glm::mix(at(x0, y0), at(x0 + 1, y0), fx);
      const glm::vec4 bottom = glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx);
      out.set_pixel(x, y, glm::mix(top, bottom, fy));
    }
  return out;
}

// 0.0123 -> "1.2".
std::string percent(double fraction) { return format_number(std::round(fraction * 1000.0) / 10.0); }

std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:%") ==
                        std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Viewer {
 public:
  explicit Viewer(const ViewOptions& o) : o_(o) {}
  // The window (or the offscreen engine) first, so a missing display is said before a large
  // volume loads.
  Result<void> open_display(const Scene& scene);
  int run(LoadedScene& loaded);

 private:
  enum class Kind { Full, Interactive };
  Result<void> start();
  Result<void> choose_reduction();
  // Keeps interactive frames in the budget when the machine's load changes: fewer slices (then a
  // smaller image) after a frame over it, back towards the chosen reduction after fast ones.
  void adapt_reduction(double ms);
  Result<void> render(Kind kind, double t_ms);
  Result<void> screenshot();
  // Applies one batch of events (one time); returns whether the session goes on.
  Result<bool> apply(const std::vector<InputEvent>& batch, double t_ms, bool replayed);
  Engine& engine() { return window_ ? window_->engine() : *offscreen_engine_; }
  void update_title(Kind kind, double ms);
  // Shows the last frame with the panel over it; the panel's edits wait in pending_edits_.
  Result<void> present();
  std::string render_flags(const view::ViewState& s, const std::string& tf_file) const;

  const ViewOptions& o_;
  LoadedScene* scene_ = nullptr;
  std::unique_ptr<view::Window> window_;
  std::optional<Engine> offscreen_engine_;
  std::optional<view::ViewController> controller_;
  Reduction reduction_, chosen_reduction_;
  bool adaptive_ = false;  // the reduction was chosen from the budget, not given
  int slow_frames_ = 0;    // interactive frames over the budget in a row
  double present_ms_ = 0.0;  // a window's blit and panel, measured at start
  double reduction_difference_ = -1.0;  // colour relative RMSE of the interactive frame against the full one at start
  double full_slicing_error_ = -1.0;    // the full frame's slicing error, estimated at start (Richardson)
  bool minimized_ = false;
  bool refine_due_ = false;
  double last_change_ms_ = 0.0;
  int frame_ = 0, screenshots_ = 0;
  std::vector<double> interactive_ms_, full_ms_;
  std::string frames_csv_ = "frame,t_ms,kind,width,height,slices,frame_ms\n";
  std::vector<InputEvent> recorded_;
  std::optional<view::Panel> panel_;
  std::vector<InputEvent> pending_edits_;
  std::string status_, plan_text_;
  bool presented_ = true;  // the window shows the last frame rendered
};

Result<void> Viewer::open_display(const Scene& scene) {
  const RenderSettings& s = scene.render;
  if (o_.offscreen) {
    EngineOptions eo;
    eo.device = o_.render.device;
    eo.validate = o_.render.validate;
    eo.on_validation_message = [](const std::string& m) { std::cerr << "vkvol: validation: " << m << "\n"; };
    VKVOL_ASSIGN(Engine engine, Engine::create(eo));
    offscreen_engine_.emplace(std::move(engine));
    return {};
  }
  if (s.supersample > 1)
    return make_error(ErrorCode::InvalidArgument,
                      "vkvol view: --supersample averages on the host; the window shows device frames (use "
                      "--offscreen, or vkvol render)");
  view::WindowOptions wo;
  wo.title = "vkvol view: " + scene.volume;
  wo.width = s.width;
  wo.height = s.height;
  wo.device = o_.render.device;
  wo.validate = o_.render.validate;
  VKVOL_ASSIGN(window_, view::Window::open(wo));
  return {};
}

Result<void> Viewer::start() {
  const RenderSettings& s = scene_->scene.render;
  VKVOL_TRY(engine().set_volume(scene_->volume));
  EngineTuning tuning;
  tuning.prune = !o_.render.no_prune;
  set_tuning(engine(), tuning);
  if (o_.render.explain) {
    // The full frame's plan, as vkvol render --explain prints it.
    VKVOL_ASSIGN(RenderPlan plan, engine().plan(scene_->resolved.tf, scene_->resolved.camera, scene_->scene.lights, s));
    print_plan(std::cout, plan);
  }

  // The camera `vkvol render` makes from an explicit position, target, up and framing: the state
  // always holds that one, so a screenshot's command line reproduces the frame exactly.
  const CameraSpec spec = scene_->scene.camera;
  const Box box = scene_->volume.bounds();
  auto canonical = [spec, box](const Camera& c, double aspect) {
    CameraSpec made_spec = spec;
    made_spec.projection = c.projection;
    made_spec.position = c.position;
    made_spec.target = c.target;
    made_spec.up = c.up;
    made_spec.fov_y_deg = c.fov_y_deg;
    made_spec.ortho_height = c.projection == Projection::Orthographic ? std::optional<double>(c.ortho_height) : std::nullopt;
    auto made = made_spec.resolve(box, aspect);
    return made.ok() && made->validate(box).ok() ? *made : c;
  };
  auto camera_for_view = [this](View v, const Camera&) -> Result<Camera> {
    Scene sided = scene_->scene;
    sided.camera.view = v;
    sided.camera.direction.reset();
    sided.camera.position.reset();
    sided.camera.target.reset();
    sided.camera.up.reset();
    sided.render.width = controller_->state().settings.width;
    sided.render.height = controller_->state().settings.height;
    VKVOL_ASSIGN(ResolvedScene r, resolve_scene(sided, scene_->volume));
    return r.camera;
  };
  const bool oriented = scene_->volume.anatomy.has_value();
  if (window_) {
    std::vector<std::string> names;
    for (const Preset& p : presets()) names.emplace_back(p.name);
    panel_.emplace(Histogram::of(scene_->volume), std::move(names));
  }
  auto preset = [this](const std::string& name) -> Result<TransferFunction> { return make_preset(name, scene_->volume); };
  view::ViewState initial{scene_->resolved.tf, scene_->resolved.camera, scene_->scene.lights, s};
  controller_.emplace(initial, camera_for_view, canonical, oriented, preset);
  return {};
}

// The interactive frame's reduction: given, or chosen from the full frame's time so an
// interactive frame fits the budget (slices first, they cost least in the picture; then size).
Result<void> Viewer::choose_reduction() {
  const view::ViewState& st = controller_->state();
  const RenderSettings& full = st.settings;
  const auto timed = [&](const RenderSettings& s, Image* out) -> Result<double> {
    const auto t0 = std::chrono::steady_clock::now();
    VKVOL_ASSIGN(Image image, engine().render(st.tf, st.camera, st.lights, s));
    if (out) *out = std::move(image);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  Image full_image;
  VKVOL_ASSIGN(const double full_ms, timed(full, &full_image));  // warm: the first frame compiled the pipelines
  const bool choose = !o_.interactive_slices && !o_.interactive_downscale;
  // A window's frame also blits and draws the panel: that time, measured, comes off the budget.
  double present_ms = 0.0;
  if (window_) {
    const auto t0 = std::chrono::steady_clock::now();
    VKVOL_TRY(present());
    present_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  present_ms_ = present_ms;
  // Cost is about proportional to slices x pixels: aim at 70 % of what is left of the budget, for
  // a loaded machine.
  const double aim = 0.7 * std::max(o_.budget_ms - present_ms, 0.2 * o_.budget_ms);

  // A candidate reduction, measured (the slower of two renders) and corrected while over 80 % of
  // the budget; its error is what the screen shows: the reduced frame scaled up as the blit does,
  // against the full frame.
  struct Candidate {
    Reduction reduction;
    double ms = 0.0, error = 0.0;
  };
  const auto measure = [&](Reduction r) -> Result<Candidate> {
    Image small;
    double ms = 0.0;
    for (int step = 0;; ++step) {
      VKVOL_ASSIGN(const double first, timed(reduced(full, r), &small));
      VKVOL_ASSIGN(const double second, timed(reduced(full, r), nullptr));
      ms = std::max(first, second);
      const int slices = reduced(full, r).slices;
      const int fewer = int(std::floor(slices * aim / ms));
      if (!choose || step >= 4 || ms + present_ms <= 0.8 * o_.budget_ms || fewer < 16) break;
      r.slices = fewer;
    }
    return Candidate{r, ms, relative_rmse_rgb(upscaled(small, full.width, full.height), full_image)};
  };
  Candidate best;
  if (!choose) {
    VKVOL_ASSIGN(best, measure({o_.interactive_slices.value_or(0), o_.interactive_downscale.value_or(1)}));
  } else if (full_ms <= aim) {
    best = Candidate{{}, full_ms, 0.0};  // the full frame fits: nothing to reduce
  } else {
    // Fewer slices at full size, or a quarter of the pixels with four times as many slices (up to
    // the full count): whichever the screen shows closer to the full frame within the budget.
    bool have = false;
    for (int d : {1, 2}) {
      const double want = aim / full_ms * d * d;
      Reduction r{std::min(full.slices, std::max(16, int(std::floor(full.slices * want)))), d};
      VKVOL_ASSIGN(const Candidate c, measure(r));
      const bool fits = c.ms + present_ms <= o_.budget_ms;
      const bool best_fits = best.ms + present_ms <= o_.budget_ms;
      if (!have || (fits && (!best_fits || c.error < best.error)) || (!fits && !best_fits && c.ms < best.ms)) best = c;
      have = true;
    }
  }
  reduction_ = chosen_reduction_ = best.reduction;
  reduction_difference_ = best.error;
  adaptive_ = choose;
  const int d = reduction_.downscale;
  const double small_ms = best.ms;
  // The full frame's slicing error against the converged image, as the error-target planner
  // estimates it: from the frames at n/4, n/2 and n slices, d_k = ||I_k - I_2k||, the order p from
  // their ratio and e_n = d_{n/2} / (2^p - 1). Light-buffer and precision error are not in it.
  if (full.slices >= 32 && full.sample_distance_world == 0.0) {
    RenderSettings half = full, quarter = full;
    half.slices = full.slices / 2;
    quarter.slices = full.slices / 4;
    VKVOL_ASSIGN(const Image half_image, engine().render(st.tf, st.camera, st.lights, half));
    VKVOL_ASSIGN(const Image quarter_image, engine().render(st.tf, st.camera, st.lights, quarter));
    const double d_half = relative_rmse_rgb(half_image, full_image);
    const double d_quarter = relative_rmse_rgb(quarter_image, half_image);
    const double p = d_half > 0.0 && d_quarter > 0.0 ? std::clamp(std::log2(d_quarter / d_half), 0.5, 3.0) : 1.0;
    full_slicing_error_ = d_half / (std::pow(2.0, p) - 1.0);
  }
  if (!o_.render.quiet) {
    std::cerr << "vkvol: full frame " << full.width << "x" << full.height << ", " << full.slices << " slices: "
              << long(full_ms) << " ms; interactive frame " << full.width / d << "x" << full.height / d << ", "
              << reduced(full, reduction_).slices << " slices: " << long(small_ms) << " ms (budget "
              << format_number(o_.budget_ms) << " ms)";
    if (reduction_difference_ >= 0.0)
      std::cerr << ", " << percent(reduction_difference_) << " % relative RMSE from the full frame";
    if (full_slicing_error_ >= 0.0)
      std::cerr << "; the full frame's slicing error is about " << percent(full_slicing_error_) << " %";
    std::cerr << "\n";
  }
  return {};
}

void Viewer::adapt_reduction(double ms) {
  const int slices = reduced(controller_->state().settings, reduction_).slices;
  const double aim = 0.7 * std::max(o_.budget_ms - present_ms_, 0.2 * o_.budget_ms);
  // One slow frame is often a one-off (a shader variant compiled for a new term): two in a row
  // are the machine.
  slow_frames_ = ms > o_.budget_ms ? slow_frames_ + 1 : 0;
  if (slow_frames_ >= 2) {
    slow_frames_ = 0;
    const int fewer = int(std::floor(slices * aim / ms));
    if (fewer >= 16) reduction_.slices = fewer;
    else if (reduction_.downscale < 4) ++reduction_.downscale;
  } else if (ms < 0.5 * o_.budget_ms) {
    if (reduction_.downscale > chosen_reduction_.downscale) --reduction_.downscale;
    else if (chosen_reduction_.slices > 0 && slices < chosen_reduction_.slices)
      reduction_.slices = std::min(chosen_reduction_.slices, int(std::ceil(slices * 1.25)));
  }
}

void Viewer::update_title(Kind kind, double ms) {
  if (!window_) return;
  const view::ViewState& st = controller_->state();
  const RenderSettings s = kind == Kind::Full ? st.settings : reduced(st.settings, reduction_);
  std::ostringstream t;
  t << "vkvol view: " << fs::path(scene_->scene.volume).filename().string() << " | "
    << (kind == Kind::Full ? "full" : "interactive") << " " << s.width << "x" << s.height << ", " << s.slices
    << " slices, " << to_string(s.technique) << ", rendered in " << long(ms) << " ms";
  // The predicted error of what is on screen: the full frame's slicing error, plus (reduced) how
  // far the reduced frame was from the full one, both measured at start.
  const double error = full_slicing_error_ + (kind == Kind::Interactive ? std::max(reduction_difference_, 0.0) : 0.0);
  if (full_slicing_error_ >= 0.0) t << ", error ~" << percent(error) << " %";
  status_ = t.str().substr(t.str().find("| ") + 2);
  window_->set_title(t.str());
}

Result<void> Viewer::present() {
  presented_ = true;
  // Two panel frames at least: a click whose press and release came in one batch of events is
  // a release Dear ImGui sees only in the frame after the press (headers and buttons act on it).
  for (int frame = 0; frame < 3; ++frame) {
    VKVOL_TRY(window_->present([this] {
      std::vector<InputEvent> edits = panel_->build(controller_->state(), status_, plan_text_);
      pending_edits_.insert(pending_edits_.end(), edits.begin(), edits.end());
    }));
    if (frame >= 1 && !panel_->settling) break;
  }
  return {};
}

Result<void> Viewer::render(Kind kind, double t_ms) {
  if (minimized_) return {};
  const view::ViewState& st = controller_->state();
  const RenderSettings s = kind == Kind::Full ? st.settings : reduced(st.settings, reduction_);
  const bool keep = o_.frames.has_value();
  const auto t0 = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };
  std::optional<Image> image;
  if (window_) {
    VKVOL_ASSIGN(image, window_->render(st.tf, st.camera, st.lights, s, keep, nullptr));
  } else {
    VKVOL_ASSIGN(Image rendered, engine().render(st.tf, st.camera, st.lights, s));
    image = std::move(rendered);
  }
  const double render_ms = since(t0);
  if (window_ && kind == Kind::Full) {
    // The panel's plan: what this frame did, as --explain prints it.
    std::ostringstream text;
    if (auto plan = engine().plan(st.tf, st.camera, st.lights, s); plan.ok()) print_plan(text, *plan);
    plan_text_ = text.str();
  }
  update_title(kind, render_ms);  // before the present, so the panel describes the frame under it
  if (window_) VKVOL_TRY(present());
  // A window's frame time is the user's: the render and its present (blit and panel).
  const double ms = since(t0);
  (kind == Kind::Full ? full_ms_ : interactive_ms_).push_back(ms);
  if (kind == Kind::Interactive && adaptive_) adapt_reduction(ms);
  if (keep) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", frame_);
    VKVOL_TRY(write_image((fs::path(*o_.frames) / name).string(), *image));
    std::ostringstream line;
    line << frame_ << "," << format_number(t_ms) << "," << (kind == Kind::Full ? "full" : "interactive") << ","
         << s.width << "," << s.height << "," << s.slices << "," << format_number(std::round(ms * 10.0) / 10.0) << "\n";
    frames_csv_ += line.str();
  }
  ++frame_;
  return {};
}

std::string Viewer::render_flags(const view::ViewState& st, const std::string& tf_file) const {
  std::string f;
  const auto add = [&f](const std::string& flag, const std::string& value) {
    f += " " + flag + (value.empty() ? "" : " " + shell_word(value));
  };
  if (!tf_file.empty()) add("--tf", tf_file);
  const Camera& c = st.camera;
  add("--camera-pos", exact(c.position));
  add("--camera-target", exact(c.target));
  add("--camera-up", exact(c.up));
  add("--fov", exact(c.fov_y_deg));
  if (c.projection == Projection::Orthographic) {
    add("--ortho", "");
    add("--ortho-height", exact(c.ortho_height));
  }
  const RenderSettings& s = st.settings;
  if (!st.lights.empty() && is_lit(s.technique)) {
    const Light& l = st.lights.front();
    if (l.type == LightType::Point) add("--light-pos", exact(l.position));
    else add(l.space == LightSpace::Camera ? "--light-camera-dir" : "--light-dir", exact(l.direction));
    add("--light-color", exact(l.color));
    add("--light-intensity", exact(l.intensity));
    add("--phase-g", exact(s.phase_g));
  }
  for (const ClipPlane& p : s.clip_planes) add("--clip", exact(p.normal) + "," + exact(p.offset));
  add("--size", std::to_string(s.width) + "x" + std::to_string(s.height));
  add("--technique", to_string(s.technique));
  add("--precision", to_string(s.precision));
  if (s.sample_distance_world > 0.0) add("--sample-distance", exact(s.sample_distance_world));
  else add("--slices", std::to_string(s.slices));
  return f;
}

Result<void> Viewer::screenshot() {
  const view::ViewState& st = controller_->state();
  VKVOL_ASSIGN(const std::string path, frame_path(o_.screenshot, ++screenshots_));
  VKVOL_TRY(check_output_path(path));
  VKVOL_ASSIGN(Image image, engine().render(st.tf, st.camera, st.lights, st.settings));
  // An edited transfer function goes beside the image, so the command below can name it.
  const bool edited = !(st.tf == scene_->resolved.tf);
  const std::string tf_file = edited ? (fs::path(path).replace_extension(".tf.json")).string() : "";
  if (edited) VKVOL_TRY(write_text_file(tf_file, st.tf.to_json()));
  const std::string paths[] = {path};
  VKVOL_TRY(write_images(paths, image, scene_->scene.exr_float ? ExrPixelType::Float : ExrPixelType::Half));
  // The scene's words, less those the state now says: the transfer function's when it was edited
  // (the saved file holds all of it) and the clip planes (repeatable: they would add up).
  std::vector<std::string> kept;
  const auto restated = [&](const std::string& name) {
    if (name == "--clip") return true;
    return edited && (name == "--tf" || name == "--window" || name == "--level" || name == "--surface" ||
                      name == "--indirect");
  };
  for (std::size_t i = 0; i < o_.render_args.size(); ++i) {
    const std::string& a = o_.render_args[i];
    const std::string name = a.substr(0, a.find('='));
    if (restated(name)) {
      if (name == a) ++i;  // its value is the next word
      continue;
    }
    kept.push_back(a);
  }
  std::string args;
  for (const std::string& a : kept) args += " " + shell_word(a);
  // stdout, one line: the command that writes this image (the same engine, camera and settings).
  std::cout << "screenshot " << path << ": vkvol render" << args << render_flags(st, tf_file) << " -o "
            << shell_word(path) << std::endl;
  return {};
}

Result<bool> Viewer::apply(const std::vector<InputEvent>& batch, double t_ms, bool replayed) {
  bool changed = false, restored = false;
  for (const InputEvent& e : batch) {
    if (replayed && window_) {
      // A recording's window changes happen to the window itself.
      if (e.type == InputEvent::Type::Resize) VKVOL_TRY(window_->resize(e.width, e.height));
      if (e.type == InputEvent::Type::Minimize || e.type == InputEvent::Type::Restore)
        window_->minimize(e.type == InputEvent::Type::Minimize);
    }
    const view::Effect effect = controller_->apply(e);
    changed = changed || effect.changed;
    if (effect.minimized) {
      restored = restored || (minimized_ && !*effect.minimized);
      minimized_ = *effect.minimized;
    }
    // A file that cannot be written is said and the session goes on: a typo in a path must not
    // close the user's window.
    if (effect.screenshot)
      if (auto r = screenshot(); !r.ok()) warn("screenshot not written: " + r.error().message);
    if (effect.toggle_panel && panel_) {
      panel_->visible = !panel_->visible;
      presented_ = false;
    }
    if (effect.save_tf) {
      if (auto r = write_text_file(*effect.save_tf, controller_->state().tf.to_json()); !r.ok())
        warn("transfer function not saved: " + r.error().message);
      else if (!o_.render.quiet)
        std::cerr << "vkvol: wrote the transfer function to " << *effect.save_tf << "\n";
    }
    if (!effect.refused.empty()) warn("edit refused: " + effect.refused);
    if (effect.quit) return false;
  }
  if (restored) {
    // Back from minimised: the full frame of whatever changed meanwhile.
    refine_due_ = false;
    VKVOL_TRY(render(Kind::Full, t_ms));
  } else if (changed && !minimized_) {
    VKVOL_TRY(render(Kind::Interactive, t_ms));
    refine_due_ = true;
    last_change_ms_ = t_ms;
  }
  return true;
}

int Viewer::run(LoadedScene& loaded) {
  scene_ = &loaded;
  std::vector<InputEvent> replay;
  if (o_.events) {
    auto read = view::read_events(*o_.events);
    if (!read.ok()) return fail(read.error());
    replay = std::move(read).value();
  }
  if (auto r = start(); !r.ok()) return fail(r.error());
  const auto run_session = [&]() -> Result<void> {
    VKVOL_TRY(render(Kind::Full, 0.0));
    VKVOL_TRY(choose_reduction());
    const double idle = o_.refine_after_ms;
    if (o_.events) {
      // Replay: a virtual clock, so frames and refinements fall where they fell when recorded.
      std::size_t i = 0;
      while (i < replay.size()) {
        const double t = replay[i].t_ms;
        if (refine_due_ && last_change_ms_ + idle <= t) {
          refine_due_ = false;
          VKVOL_TRY(render(Kind::Full, last_change_ms_ + idle));
          continue;
        }
        std::vector<InputEvent> batch;
        while (i < replay.size() && replay[i].t_ms == t) batch.push_back(replay[i++]);
        VKVOL_ASSIGN(const bool go_on, apply(batch, t, true));
        if (window_) {
          window_->poll(0.0, t, false);
          pending_edits_.clear();  // a replay's edits are in the recording, none come from the panel
          if (!presented_) VKVOL_TRY(present());
        }
        if (!go_on || (window_ && window_->close_requested())) return {};
      }
      if (refine_due_) VKVOL_TRY(render(Kind::Full, last_change_ms_ + idle));
      return {};
    }
    const auto start = std::chrono::steady_clock::now();
    const auto now_ms = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    };
    while (true) {
      const double wait_ms = !pending_edits_.empty() ? 0.0
                             : refine_due_         ? std::max(0.0, last_change_ms_ + idle - now_ms())
                                                   : 250.0;
      std::vector<InputEvent> batch = window_->poll(wait_ms / 1000.0, now_ms(), true);
      batch.insert(batch.end(), pending_edits_.begin(), pending_edits_.end());
      pending_edits_.clear();
      const double t = now_ms();
      for (InputEvent& e : batch) e.t_ms = t;  // one batch, one time: it replays as one frame
      recorded_.insert(recorded_.end(), batch.begin(), batch.end());
      const int frames_before = frame_;
      VKVOL_ASSIGN(const bool go_on, apply(batch, t, false));
      if (!go_on || window_->close_requested()) return {};
      if (refine_due_ && now_ms() >= last_change_ms_ + idle) {
        refine_due_ = false;
        VKVOL_TRY(render(Kind::Full, now_ms()));
      }
      // The panel needs a frame for every input (hover, typing); a new image was presented already.
      if (frame_ == frames_before && (!batch.empty() || !presented_)) VKVOL_TRY(present());
    }
    return {};
  };
  const Result<void> session = run_session();
  // What was recorded is kept even when the session ended on an error: it replays the error.
  if (o_.record) {
    if (auto r = write_text_file(*o_.record, view::events_json(recorded_)); !r.ok()) return fail(r.error());
  }
  if (o_.frames) {
    if (auto r = write_text_file((fs::path(*o_.frames) / "frames.csv").string(), frames_csv_); !r.ok())
      return fail(r.error());
  }
  const std::uint64_t messages =
      window_ ? window_->validation_messages() + window_->engine().validation_message_count()
              : engine().validation_message_count();
  if (!session.ok()) return fail(session.error());
  if (!o_.render.quiet) {
    std::cerr << "vkvol: " << interactive_ms_.size() << " interactive frames, median "
              << long(interactive_ms_.empty() ? 0.0 : median(interactive_ms_)) << " ms, max "
              << long(interactive_ms_.empty() ? 0.0 : *std::max_element(interactive_ms_.begin(), interactive_ms_.end()))
              << " ms, " << std::count_if(interactive_ms_.begin(), interactive_ms_.end(),
                                          [&](double ms) { return ms > o_.budget_ms; })
              << " over the budget of " << format_number(o_.budget_ms) << " ms; " << full_ms_.size()
              << " full frames, median " << long(full_ms_.empty() ? 0.0 : median(full_ms_)) << " ms";
    if (window_) std::cerr << "; swapchain made " << window_->swapchain_recreations() + 1 << " times";
    std::cerr << "\n";
  }
  if (o_.render.validate && messages > 0)
    return fail(std::to_string(messages) + " validation message(s) during the session", kExitFailure);
  return kExitOk;
}

}  // namespace

int run_viewer(const ViewOptions& options, const Scene& scene) {
  Viewer viewer(options);
  if (auto r = viewer.open_display(scene); !r.ok())
    return fail(r.error(), r.error().code == ErrorCode::InvalidArgument ? kExitUsage : kExitFailure);
  LoadedScene loaded;
  if (const auto failed = load_scene_volume(options.render, scene, loaded)) return *failed;
  if (options.frames) {
    std::error_code ec;
    fs::create_directories(*options.frames, ec);
    if (ec || !fs::is_directory(*options.frames))
      return fail("--frames: cannot make directory '" + *options.frames + "': " + ec.message(), kExitFailure);
  }
  return viewer.run(loaded);
}

}  // namespace vkvol::cli
