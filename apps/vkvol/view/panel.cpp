#include "view/panel.h"

#if VKVOL_HAVE_WINDOW

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vkvol::cli::view {
namespace {

InputEvent edit(const char* what) {
  InputEvent e;
  e.type = InputEvent::Type::Edit;
  e.what = what;
  return e;
}

// An sRGB colour (0..255) as the linear value the sRGB swapchain encodes back to it.
ImU32 srgb(int r, int g, int b) {
  const auto linear = [](int v) {
    const float c = float(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  return ImGui::ColorConvertFloat4ToU32(ImVec4(linear(r), linear(g), linear(b), 1.0f));
}

ImU32 colour(glm::dvec3 c, float alpha = 1.0f) {
  // Linear colours shown on an sRGB swapchain: the blit encodes, ImGui draws them as given.
  return ImGui::ColorConvertFloat4ToU32(ImVec4(float(c.r), float(c.g), float(c.b), alpha));
}

}  // namespace

Panel::Panel(const Histogram& histogram, std::vector<std::string> presets)
    : data_low_(histogram.value_min()), data_high_(histogram.value_max()), presets_(std::move(presets)) {
  if (!(data_high_ > data_low_)) data_high_ = data_low_ + 1.0;
  // The bins spread over [value_min, value_max] at their own centres, 256 columns at most.
  const int columns = 256;
  log_counts_.assign(columns, 0.0f);
  for (int i = 0; i < histogram.bins(); ++i) {
    const double u = (histogram.bin_center(i) - data_low_) / (data_high_ - data_low_);
    const int c = std::clamp(int(u * columns), 0, columns - 1);
    log_counts_[std::size_t(c)] += float(histogram.counts()[std::size_t(i)]);
  }
  float top = 0.0f;
  for (float& v : log_counts_) top = std::max(top, v = std::log1p(v));
  if (top > 0.0f)
    for (float& v : log_counts_) v /= top;
}

void Panel::transfer_function_editor(const ViewState& state, std::vector<InputEvent>& edits) {
  const TransferFunction& tf = state.tf;
  // The canvas spans the data and every point, in data units; a normalised function's points
  // are fractions of the data range.
  const auto to_data = [&](double v) { return tf.normalized ? data_low_ + v * (data_high_ - data_low_) : v; };
  const auto from_data = [&](double d) { return tf.normalized ? (d - data_low_) / (data_high_ - data_low_) : d; };
  double lo = data_low_, hi = data_high_;
  for (const ControlPoint& p : tf.points) {
    lo = std::min(lo, to_data(p.value));
    hi = std::max(hi, to_data(p.value));
  }
  if (!(hi > lo)) hi = lo + 1.0;

  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 64.0f), 120.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("tf canvas", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const auto x_of = [&](double value) { return origin.x + float((to_data(value) - lo) / (hi - lo)) * size.x; };
  const auto y_of = [&](double alpha) { return origin.y + (1.0f - float(alpha)) * size.y; };
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), srgb(30, 30, 34));
  // Histogram, log counts, over the data's span.
  const float x0 = origin.x + float((data_low_ - lo) / (hi - lo)) * size.x;
  const float x1 = origin.x + float((data_high_ - lo) / (hi - lo)) * size.x;
  const float column = (x1 - x0) / float(log_counts_.size());
  for (std::size_t i = 0; i < log_counts_.size(); ++i) {
    if (log_counts_[i] <= 0.0f) continue;
    const float x = x0 + float(i) * column;
    draw->AddRectFilled(ImVec2(x, origin.y + size.y * (1.0f - log_counts_[i])),
                        ImVec2(x + std::max(column, 1.0f), origin.y + size.y), srgb(90, 90, 100));
  }
  // Opacity curve and the points in their colours.
  for (std::size_t i = 0; i + 1 < tf.points.size(); ++i)
    draw->AddLine(ImVec2(x_of(tf.points[i].value), y_of(tf.points[i].alpha)),
                  ImVec2(x_of(tf.points[i + 1].value), y_of(tf.points[i + 1].alpha)), srgb(230, 230, 230), 1.5f);
  for (std::size_t i = 0; i < tf.points.size(); ++i) {
    const ImVec2 c(x_of(tf.points[i].value), y_of(tf.points[i].alpha));
    draw->AddCircleFilled(c, 5.0f, colour(tf.points[i].color));
    draw->AddCircle(c, 5.0f, int(i) == selected_ ? srgb(255, 220, 0) : srgb(255, 255, 255));
  }

  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const auto value_at = [&](float x) { return from_data(lo + double((x - origin.x) / size.x) * (hi - lo)); };
  const auto alpha_at = [&](float y) { return std::clamp(1.0 - double((y - origin.y) / size.y), 0.0, 1.0); };
  int nearest = -1;
  float best = 8.0f * 8.0f;
  for (std::size_t i = 0; i < tf.points.size(); ++i) {
    const float dx = x_of(tf.points[i].value) - mouse.x, dy = y_of(tf.points[i].alpha) - mouse.y;
    if (dx * dx + dy * dy < best) {
      best = dx * dx + dy * dy;
      nearest = int(i);
    }
  }
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    if (nearest >= 0) {
      selected_ = nearest;
      dragging_ = true;
    } else {
      InputEvent e = edit("tf-add");
      e.value = value_at(mouse.x);
      e.alpha = alpha_at(mouse.y);
      edits.push_back(e);
      dragging_ = false;
    }
  }
  if (ImGui::IsItemClicked(ImGuiMouseButton_Right) && nearest >= 0) {
    InputEvent e = edit("tf-remove");
    e.index = nearest;
    edits.push_back(e);
    selected_ = -1;
  }
  if (dragging_ && ImGui::IsMouseDown(ImGuiMouseButton_Left) && selected_ >= 0 &&
      std::size_t(selected_) < tf.points.size() && (ImGui::GetIO().MouseDelta.x != 0.0f || ImGui::GetIO().MouseDelta.y != 0.0f)) {
    InputEvent e = edit("tf-point");
    e.index = selected_;
    e.value = value_at(mouse.x);
    e.alpha = alpha_at(mouse.y);
    edits.push_back(e);
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) dragging_ = false;
  if (selected_ >= int(tf.points.size())) selected_ = -1;
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped("click: add a point, drag: move it, right-click: remove");
  ImGui::PopStyleColor();

  if (selected_ >= 0) {
    const ControlPoint& p = tf.points[std::size_t(selected_)];
    float c[3] = {float(p.color.r), float(p.color.g), float(p.color.b)};
    ImGui::Text("point %d: value %.4g, opacity %.3g", selected_, to_data(p.value), p.alpha);
    if (ImGui::ColorEdit3("colour", c)) {
      InputEvent e = edit("tf-color");
      e.index = selected_;
      e.color = {c[0], c[1], c[2]};
      edits.push_back(e);
    }
  }
  if (!presets_.empty() && ImGui::BeginCombo("preset", "choose...")) {
    for (const std::string& name : presets_)
      if (ImGui::Selectable(name.c_str())) {
        InputEvent e = edit("tf-preset");
        e.name = name;
        edits.push_back(e);
        selected_ = -1;
      }
    ImGui::EndCombo();
  }
  ImGui::InputText("##path", save_path_, sizeof save_path_);
  ImGui::SameLine();
  if (ImGui::Button("save") && save_path_[0]) {
    InputEvent e = edit("tf-save");
    e.name = save_path_;
    edits.push_back(e);
  }
  float weight = float(tf.surface.weight);
  if (ImGui::SliderFloat("surface", &weight, 0.0f, 1.0f)) {
    InputEvent e = edit("surface-weight");
    e.value = weight;
    edits.push_back(e);
  }
  if (state.settings.technique != Technique::Translucent) return;
  // Translucency: the indirect model, Kniss's blur and the selected point's transport colour.
  int model = tf.indirect.model == IndirectModel::Physical ? 1 : 0;
  if (ImGui::Combo("indirect", &model, "kniss\0physical\0")) {
    InputEvent e = edit("indirect-model");
    e.name = model == 1 ? "physical" : "kniss";
    edits.push_back(e);
  }
  if (selected_ >= 0 && tf.indirect.model == IndirectModel::Kniss) {
    const ControlPoint& p = tf.points[std::size_t(selected_)];
    const glm::dvec3 t = p.transport.value_or(glm::dvec3(1.0 - p.alpha));
    float c[3] = {float(t.r), float(t.g), float(t.b)};
    if (ImGui::ColorEdit3("transport", c)) {
      InputEvent e = edit("tf-transport");
      e.index = selected_;
      e.color = {c[0], c[1], c[2]};
      edits.push_back(e);
    }
  }
  if (tf.indirect.model == IndirectModel::Kniss) {
    float angle = float(tf.indirect.blur_angle_deg);
    if (ImGui::SliderFloat("blur angle", &angle, 0.0f, 90.0f, "%.1f deg")) {
      InputEvent e = edit("blur-angle");
      e.value = angle;
      edits.push_back(e);
    }
  }
}

std::vector<InputEvent> Panel::build(const ViewState& state, const std::string& status, const std::string& plan) {
  std::vector<InputEvent> edits;
  if (!visible) return edits;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  // As tall as its open sections, never taller than the window.
  ImGui::SetNextWindowSize(ImVec2(280, 0), ImGuiCond_Always);  // 0: fit the height to the content
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("vkvol (h hides)");
  ImGui::TextWrapped("%s", status.c_str());
  if (ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen))
    transfer_function_editor(state, edits);
  if (is_lit(state.settings.technique) && !state.lights.empty() &&
      ImGui::CollapsingHeader("Light")) {
    const Light& l = state.lights.front();
    float c[3] = {float(l.color.r), float(l.color.g), float(l.color.b)};
    if (ImGui::ColorEdit3("light colour", c)) {
      InputEvent e = edit("light-color");
      e.color = {c[0], c[1], c[2]};
      edits.push_back(e);
    }
    float intensity = float(l.intensity);
    if (ImGui::SliderFloat("intensity", &intensity, 0.0f, 100.0f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
      InputEvent e = edit("light-intensity");
      e.value = intensity;
      edits.push_back(e);
    }
    float g = float(state.settings.phase_g);
    if (ImGui::SliderFloat("phase g", &g, -0.95f, 0.95f)) {
      InputEvent e = edit("phase-g");
      e.value = g;
      edits.push_back(e);
    }
    ImGui::TextDisabled("shift+drag in the view moves the light");
  }
  if (ImGui::CollapsingHeader("Clip planes")) {
    const std::vector<ClipPlane>& planes = state.settings.clip_planes;
    for (std::size_t i = 0; i < planes.size(); ++i) {
      ImGui::PushID(int(i));
      float offset = float(planes[i].offset);
      ImGui::SetNextItemWidth(150.0f);
      const double reach = 2.0 * glm::length(state.camera.target - state.camera.position) + 1.0;
      if (ImGui::SliderFloat("offset", &offset, float(-reach), float(reach))) {
        InputEvent e = edit("clip-offset");
        e.index = int(i);
        e.value = offset;
        edits.push_back(e);
      }
      ImGui::SameLine();
      if (ImGui::Button("remove")) {
        InputEvent e = edit("clip-remove");
        e.index = int(i);
        edits.push_back(e);
      }
      ImGui::PopID();
    }
    if (int(planes.size()) < RenderSettings::kMaxClipPlanes && ImGui::Button("cut away the near half"))
      edits.push_back(edit("clip-add"));
  }
  if (ImGui::CollapsingHeader("Render plan")) {
    ImGui::BeginChild("plan", ImVec2(0, 240), true, ImGuiWindowFlags_HorizontalScrollbar);
    ImGui::TextUnformatted(plan.c_str());
    ImGui::EndChild();
  }
  // An auto-sized window takes its new size a frame after its content changed.
  const float content_end = ImGui::GetCursorPosY();
  settling = content_end != last_content_end_;
  last_content_end_ = content_end;
  ImGui::End();
  return edits;
}

}  // namespace vkvol::cli::view

#else  // no window, so no panel to draw

namespace vkvol::cli::view {
Panel::Panel(const Histogram&, std::vector<std::string>) : data_low_(0.0), data_high_(1.0) {}
std::vector<InputEvent> Panel::build(const ViewState&, const std::string&, const std::string&) { return {}; }
}  // namespace vkvol::cli::view

#endif
