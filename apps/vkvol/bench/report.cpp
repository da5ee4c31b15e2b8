#include "bench/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vkvol/version.h"

namespace vkvol::cli {
namespace {

using Json = nlohmann::ordered_json;  // keys in column order

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string cell_text(const Cell& c, int digits) {
  switch (c.index()) {
    case 1: return std::get<std::string>(c);
    case 2: return number(std::get<double>(c), digits);
    case 3: return std::to_string(std::get<std::int64_t>(c));
    case 4: return std::get<bool>(c) ? "1" : "0";
    default: return "";
  }
}

// CSV quoting for text that holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

Json cell_json(const Cell& c) {
  switch (c.index()) {
    case 1: return std::get<std::string>(c);
    case 2: {
      const double v = std::get<double>(c);
      return std::isfinite(v) ? Json(v) : Json(nullptr);
    }
    case 3: return std::get<std::int64_t>(c);
    case 4: return std::get<bool>(c);
    default: return nullptr;
  }
}

std::string fixed(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string light_text(const Point& p) { return p.light_w == 0 ? "–" : std::to_string(p.light_w) + "²"; }

Cell target_only(const Point& p, Cell value) { return p.error_target > 0 ? value : Cell{}; }

std::vector<Column> make_columns() {
  using I = std::int64_t;
  std::vector<Column> c = {
      {"scene", [](const Point& p) -> Cell { return p.scene; }},
      {"technique", [](const Point& p) -> Cell { return std::string(to_string(p.technique)); }, 6, "technique",
       "technique"},
      {"width", [](const Point& p) -> Cell { return I(p.width); }},
      {"height", [](const Point& p) -> Cell { return I(p.height); }},
      {"slices", [](const Point& p) -> Cell { return I(p.slices); }, 6, "slices", "slices"},
      {"slices_drawn", [](const Point& p) -> Cell { return I(p.slices_drawn); }},
      {"precision", [](const Point& p) -> Cell { return std::string(to_string(p.precision)); }, 6, "prec.", "prec."},
      {"light_scale", [](const Point& p) -> Cell { return p.light_scale; }, 4, "light", "light", light_text},
      {"light_width", [](const Point& p) -> Cell { return I(p.light_w); }},
      {"light_height", [](const Point& p) -> Cell { return I(p.light_h); }},
      {"tight_bounds", [](const Point& p) -> Cell { return p.tuning.tight_bounds; }},
      {"frames", [](const Point& p) -> Cell { return I(p.frames); }},
      {"gpu_ms_median", [](const Point& p) -> Cell { return p.gpu_med; }, 6, "GPU ms", "GPU ms",
       [](const Point& p) {
         return p.error_target > 0 ? fixed("%.0f", p.gpu_med)
                                   : fixed("%.0f", p.gpu_med) + " (" + fixed("%.0f", p.gpu_min) + "–" +
                                         fixed("%.0f", p.gpu_max) + ")";
       }},
      {"gpu_ms_min", [](const Point& p) -> Cell { return p.gpu_min; }},
      {"gpu_ms_max", [](const Point& p) -> Cell { return p.gpu_max; }},
      {"host_ms_median", [](const Point& p) -> Cell { return p.host_med; }, 6, "host ms", "",
       [](const Point& p) { return fixed("%.0f", p.host_med); }},
      {"host_ms_min", [](const Point& p) -> Cell { return p.host_min; }},
      {"host_ms_max", [](const Point& p) -> Cell { return p.host_max; }},
      {"eye_ms", [](const Point& p) -> Cell { return p.eye_ms; }, 6, "eye / light / other ms", "",
       [](const Point& p) {
         return fixed("%.0f", p.eye_ms) + " / " + fixed("%.0f", p.light_ms) + " / " + fixed("%.0f", p.other_ms);
       }},
      {"light_ms", [](const Point& p) -> Cell { return p.light_ms; }},
      {"other_ms", [](const Point& p) -> Cell { return p.other_ms; }},
      {"fragments", [](const Point& p) -> Cell { return p.fragments; }, 8},
      {"fragments_per_s", [](const Point& p) -> Cell { return p.fragments_per_s; }},
      {"ceiling_fraction", [](const Point& p) -> Cell { return p.ceiling_fraction; }, 4, "ceiling", "",
       [](const Point& p) { return fixed("%.0f%%", 100.0 * p.ceiling_fraction); }},
      {"fetch_ceiling_fraction", [](const Point& p) -> Cell { return p.fetch_fraction; }, 4},
      {"drawn_box_fraction", [](const Point& p) -> Cell { return p.drawn_box_fraction; }, 4},
      {"rel_rmse", [](const Point& p) -> Cell { return p.rel_rmse; }, 6, "rel. RMSE", "measured",
       [](const Point& p) {
         return p.error_target > 0 ? fixed("%.3g%%", 100.0 * p.rel_rmse) : fixed("%.2f%%", 100.0 * p.rel_rmse);
       }},
      {"psnr_db", [](const Point& p) -> Cell { return p.psnr; }, 5, "PSNR dB", "",
       [](const Point& p) { return fixed("%.1f", p.psnr); }},
      {"max_abs_r", [](const Point& p) -> Cell { return p.max_abs[0]; }, 5, "max abs (rgb)", "",
       [](const Point& p) {
         return fixed("%.3f", p.max_abs[0]) + " " + fixed("%.3f", p.max_abs[1]) + " " + fixed("%.3f", p.max_abs[2]);
       }},
      {"max_abs_g", [](const Point& p) -> Cell { return p.max_abs[1]; }, 5},
      {"max_abs_b", [](const Point& p) -> Cell { return p.max_abs[2]; }, 5},
      {"max_abs_a", [](const Point& p) -> Cell { return p.max_abs[3]; }, 5},
      {"device_bytes", [](const Point& p) -> Cell { return I(p.device_bytes); }, 6, "MiB", "",
       [](const Point& p) { return fixed("%.0f", double(p.device_bytes) / (1024.0 * 1024.0)); }},
      {"pareto", [](const Point& p) -> Cell { return p.pareto; }, 6, "Pareto", "",
       [](const Point& p) { return std::string(p.pareto ? "★" : ""); }},
      // Empty (JSON null) on sweep points.
      {"error_target", [](const Point& p) { return target_only(p, p.error_target); }, 4, "", "target",
       [](const Point& p) { return fixed("%.3g%%", 100.0 * p.error_target); }},
      {"predicted_error", [](const Point& p) { return target_only(p, p.predicted_error); }, 6, "", "predicted",
       [](const Point& p) { return fixed("%.3g%%", 100.0 * p.predicted_error); }},
      {"target_met", [](const Point& p) { return target_only(p, p.rel_rmse <= p.error_target); }, 6, "", "met",
       [](const Point& p) { return std::string(p.rel_rmse <= p.error_target ? "yes" : "no"); }},
      {"calibration_ms", [](const Point& p) { return target_only(p, p.calibration_ms); }, 6, "", "calibration ms",
       [](const Point& p) { return fixed("%.0f", p.calibration_ms); }},
      {"variant", [](const Point& p) -> Cell { return p.variant; }, 6, "variant", "variant"},
      {"replayed", [](const Point& p) -> Cell { return p.replayed; }},
      {"error_size", [](const Point& p) -> Cell {
         return std::to_string(p.error_width) + "x" + std::to_string(p.error_height);
       }},
      {"reference", [](const Point& p) -> Cell { return p.reference; }, 6, "ref.", "ref."},
      {"reference_noise", [](const Point& p) -> Cell { return p.reference_noise; }, 4},
      {"reference_change", [](const Point& p) -> Cell { return p.reference_change; }, 4},
  };
  return c;
}

std::string markdown_cell(const Column& c, const Point& p) {
  return c.markdown ? c.markdown(p) : cell_text(c.value(p), c.digits);
}

// One table of bench.md: the columns with a header in it, one row per point.
std::string markdown_table(const std::vector<const Point*>& points, std::string Column::*header) {
  const std::vector<Column>& columns = bench_columns();
  std::string head = "|", rule = "|";
  for (const Column& c : columns) {
    if ((c.*header).empty()) continue;
    head += " " + c.*header + " |";
    const Cell sample = points.empty() ? Cell{} : c.value(*points.front());
    rule += sample.index() == 1 ? "---|" : "---:|";
  }
  std::string out = head + "\n" + rule + "\n";
  for (const Point* p : points) {
    out += "|";
    for (const Column& c : columns)
      if (!(c.*header).empty()) out += " " + markdown_cell(c, *p) + " |";
    out += "\n";
  }
  return out;
}

}  // namespace

std::vector<ReferenceCheck> reference_checks(const std::vector<Point>& points) {
  std::vector<ReferenceCheck> checks;
  for (const Point& p : points) {
    if (p.reference != "cpu" || !(p.reference_change > 0.0)) continue;
    const std::string name = reference_model_name(p.technique);
    auto same = [&](const ReferenceCheck& c) {
      return c.scene == p.scene && c.model == name && c.width == p.error_width && c.height == p.error_height;
    };
    auto it = std::find_if(checks.begin(), checks.end(), same);
    if (it == checks.end()) {
      checks.push_back({p.scene, name, p.error_width, p.error_height, p.reference_change, p.rel_rmse, false});
      it = checks.end() - 1;
    }
    it->smallest_error = std::min(it->smallest_error, p.rel_rmse);
  }
  for (ReferenceCheck& c : checks) c.trusted = c.smallest_error >= kReferenceCheckFactor * c.change;
  return checks;
}

std::string reference_check_text(const ReferenceCheck& c) {
  const std::string head = c.scene + ", " + c.model + " at " + std::to_string(c.width) + "x" +
                           std::to_string(c.height) + ": refining the CPU reference (" +
                           (c.model == "translucency"        ? "steps halved, its light rays kept"
                            : c.model == "single scattering" ? "steps halved, light rays doubled"
                                                             : "step halved") +
                           ") changes it by " + fixed("%.3g%%", 100.0 * c.change) +
                           "; the smallest error it judges is " + fixed("%.3g%%", 100.0 * c.smallest_error);
  return c.trusted ? head + ", at least " + number(kReferenceCheckFactor, 3) + " times that: trusted"
                   : head + ", less than " + number(kReferenceCheckFactor, 3) +
                         " times that: errors near it measure the reference, not the renderer (refine it with "
                         "--reference-step and --reference-light-rays)";
}

const std::vector<Column>& bench_columns() {
  static const std::vector<Column> columns = make_columns();
  return columns;
}

std::string csv_text(const std::vector<Point>& points) {
  std::string out;
  for (const Column& c : bench_columns()) out += (out.empty() ? "" : ",") + c.name;
  out += "\n";
  for (const Point& p : points) {
    const std::vector<Column>& columns = bench_columns();
    for (std::size_t i = 0; i < columns.size(); ++i)
      out += (i ? "," : "") + csv_field(cell_text(columns[i].value(p), columns[i].digits));
    out += "\n";
  }
  return out;
}

std::string json_text(const std::vector<Point>& points, const BenchContext& context) {
  Json doc;
  doc["vkvol"] = version_string();
  doc["device"] = context.device;
  doc["cpu"] = context.cpu;
  doc["ceilings"] = Json::array();
  for (const SceneCase& c : *context.cases)
    doc["ceilings"].push_back({{"scene", c.name},
                               {"trivial_fragments_per_s", c.ceiling_trivial},
                               {"fetch_fragments_per_s", c.ceiling_fetch}});
  doc["points"] = Json::array();
  for (const Point& p : points) {
    Json row = Json::object();
    for (const Column& c : bench_columns()) row[c.name] = cell_json(c.value(p));
    doc["points"].push_back(std::move(row));
  }
  return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string markdown_text(const std::vector<Point>& points, const BenchContext& context) {
  std::ostringstream out;
  out << "Device: " << context.device << "; CPU: " << context.cpu
      << ". GPU ms: median (min–max) of the timed frames; "
         "eye/light/other: one extra frame with a timestamp pair around every pass; error against the converged "
         "CPU reference; ceiling: achieved fragments/s over the trivial shader's; ★ Pareto front per technique.\n\n";
  for (const SceneCase& c : *context.cases) {
    out << "### " << c.name << " (" << c.volume_spec << ")\n\n";
    if (c.ceiling_trivial > 0)
      out << "Throughput ceiling: trivial shader " << number(c.ceiling_trivial / 1e6, 4)
          << " Mfragments/s, volume fetch " << number(c.ceiling_fetch / 1e6, 4) << " Mfragments/s.\n\n";
    std::vector<const Point*> sweep, targets;
    for (const Point& p : points)
      if (p.scene == c.name) (p.error_target > 0 ? targets : sweep).push_back(&p);
    double ms_noise = -1.0;
    for (const Point& p : points)
      if (p.scene == c.name && p.reference == "ms") ms_noise = std::max(ms_noise, p.reference_noise);
    if (ms_noise >= 0.0)
      out << "Lit techniques (ref. ms) against multiple scattering, path traced on the CPU; error over RGB; the "
             "reference's own estimated noise "
          << fixed("%.2f%%", 100.0 * ms_noise) << " relative RMSE.\n\n";
    for (const ReferenceCheck& check : reference_checks(points))
      if (check.scene == c.name) out << "Reference check — " << reference_check_text(check) << ".\n\n";
    if (!sweep.empty()) out << markdown_table(sweep, &Column::sweep_header) << "\n";
    if (!targets.empty())
      out << "Error targets (`--error-targets`): the settings `choose_for_error` picked, its predicted error and the "
             "measured one.\n\n"
          << markdown_table(targets, &Column::target_header) << "\n";
  }
  return out.str();
}

}  // namespace vkvol::cli
