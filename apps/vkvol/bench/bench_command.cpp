#include "bench/bench_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/plot.h"
#include "bench/report.h"
#include "bench/sweep.h"
#include "exit_status.h"
#include "vkvol/output.h"

namespace vkvol::cli {
namespace {

namespace fs = std::filesystem;

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  return "unknown CPU";
}

std::string file_stem(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '-';
  return out;
}

}  // namespace

int run_bench(std::span<const std::string> args) {
  BenchOptions o;
  const Command command = bench_command(o);
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(command, args, operands)) return *done;
  o.scenes = operands;
  if (!o.error_targets.empty() && (o.slices || o.precisions || o.light_scales))
    return fail("--error-targets chooses slices, precision and light buffer: it excludes those --sweep axes", kExitUsage);
  const int frames = o.frames.value_or(o.quick ? 2 : 3);

  std::vector<SceneCase> cases;
  if (o.scenes.empty()) o.scenes.emplace_back();
  for (const std::string& path : o.scenes) {
    auto c = load_case(path, o);
    if (!c.ok()) return fail(c.error());
    cases.push_back(std::move(c).value());
  }
  EngineOptions engine_options;
  engine_options.device = o.device;
  auto engine = Engine::create(engine_options);
  if (!engine.ok()) return fail(engine.error());
  const BenchContext context{engine->device().name, cpu_name(), &cases};

  SweepPlan plan = plan_sweep(cases, o, frames);
  std::cerr << "vkvol bench: " << plan.points.size() << " points on " << context.device << " (" << context.cpu
            << "), " << frames << " timed frames each\n";
  for (const std::string& dir : {o.out_dir, o.cache_dir}) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return fail("could not create '" + dir + "': " + ec.message(), kExitFailure);
  }
  double seconds = 0.0;
  if (auto r = run_sweep(*engine, cases, plan, o, frames, seconds); !r.ok()) return fail(r.error());

  mark_pareto(plan.points);
  for (const ReferenceCheck& check : reference_checks(plan.points))
    if (!check.trusted) std::cerr << "vkvol bench: warning: " << reference_check_text(check) << "\n";
  const fs::path out(o.out_dir);
  const std::string md = markdown_text(plan.points, context);
  Result<void> written = write_text_file((out / "bench.csv").string(), csv_text(plan.points));
  if (written.ok()) written = write_text_file((out / "bench.json").string(), json_text(plan.points, context));
  if (written.ok()) written = write_text_file((out / "bench.md").string(), md);
  std::vector<std::string> plots;
  for (const SceneCase& c : cases) {
    if (!written.ok()) break;
    const fs::path svg = out / ("bench-" + file_stem(c.name) + ".svg");
    written = write_text_file(svg.string(), svg_text(plan.points, c.name, c.volume_spec + " on " + context.device));
    plots.push_back(svg.filename().string());
  }
  if (!written.ok()) return fail(written.error());
  std::cout << md << "wrote " << (out / "bench.csv").string() << ", bench.json, bench.md";
  for (const std::string& p : plots) std::cout << ", " << p;
  std::cout << " in " << o.out_dir << " (" << format_number(seconds) << " s)\n";
  return kExitOk;
}

}  // namespace vkvol::cli
