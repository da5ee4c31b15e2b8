// vkvol: the command-line front end. Picks the command, which parses its own flag table, drives
// the engine and ends with an exit status: 0 success, 1 runtime failure, 2 usage error, 3 no
// Vulkan device (exit_status.h).
#include <csignal>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "bench/bench_command.h"
#include "exit_status.h"
#include "info_command.h"
#include "render_command.h"
#include "switching_report.h"
#include "view/view_command.h"
#include "vkvol/output.h"
#include "vkvol/version.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

struct Entry {
  const char* name;
  int (*run)(std::span<const std::string>);
};
constexpr Entry kCommands[] = {
    {"render", run_render},
    {"view", run_view},
    {"info", run_info},
    {"presets", run_presets},
    {"switching-report", run_switching_report},
    {"bench", run_bench},
};

std::string overview() {
  RenderOptions render;
  InfoOptions info;
  Command info_own = info_command(info);
  info_own.groups.resize(1);  // its volume-loading flags are render's, printed once
  SwitchingReportOptions report;
  BenchOptions bench;
  std::string demos;
  for (std::string_view d : demo_volume_names()) demos += (demos.empty() ? "demo:" : ", demo:") + std::string(d);
  std::string text = "vkvol: slice-based volume rendering on Vulkan\n\nUsage:\n" + help_text(render_command(render)) +
                     "\n" + help_text(info_own) + "\n";
  ViewOptions view;
  for (const Command& c : {view_command(view), presets_command(), switching_report_command(report), bench_command(bench)})
  {
    const std::size_t sentence = c.summary.find(". ");
    const std::string first = sentence == std::string::npos ? c.summary : c.summary.substr(0, sentence + 1);
    text += c.usage + "\n  " + first + " See vkvol " + c.name + " --help.\n\n";
  }
  Command global;
  global.usage = "Global options:";
  global.groups.push_back({"", {{"-h, --help", "", "this help; after a command, that command's", "off", {}},
                                {"--version", "", "print the version", "off", {}}}});
  text += help_text(global) + "\n";
  text += "Built-in volumes: " + demos + ", each with ?n=N [default n: 64].\n"
          "Exit status: 0 success, 1 runtime failure, 2 usage error, 3 no Vulkan device.\n";
  return text;
}

int run(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << overview();
    return kExitUsage;
  }
  const std::string& first = args[0];
  if (first == "-h" || first == "--help" || first == "help") {
    std::cout << overview();
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "vkvol " << version_string() << "\n";
    return kExitOk;
  }
  for (const Entry& e : kCommands)
    if (first == e.name) return e.run(std::span<const std::string>(args).subspan(1));
  if (!first.empty() && first[0] == '-') return fail("unknown option '" + first + "' (see vkvol --help)", kExitUsage);
  std::string names;
  for (const Entry& e : kCommands) names += (names.empty() ? "" : ", ") + std::string(e.name);
  return fail("unknown command '" + first + "' (expected " + names + "; see vkvol --help)", kExitUsage);
}

// An interrupted write must leave nothing behind: the temporaries go, then the signal takes its
// default course (so the exit status still says which signal ended the run).
extern "C" void on_terminating_signal(int signal) {
  remove_unfinished_writes();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace
}  // namespace vkvol::cli

int main(int argc, char** argv) {
  // Over a file-size limit the kernel's default is to kill the process, leaving a partial
  // temporary file; ignored, the write fails with EFBIG and the writers clean up and report it.
  std::signal(SIGXFSZ, SIG_IGN);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, vkvol::cli::on_terminating_signal);
  try {
    return vkvol::cli::run(argc, argv);
  } catch (const std::exception& e) {
    // The engine returns errors; this only catches what the standard library throws (bad_alloc).
    return vkvol::cli::fail(std::string(e.what()), vkvol::cli::kExitFailure);
  }
}
