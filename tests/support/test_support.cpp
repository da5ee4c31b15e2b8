#include "test_support.h"

#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>

namespace vkvol::test {

TempDir::TempDir() {
  std::random_device rd;
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("vkvol-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(path_)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {
std::atomic<std::uint64_t> g_messages{0};
}

Engine& shared_engine() {
  static Engine* engine = [] {
    EngineOptions options;
    options.validate = true;
    options.on_validation_message = [](const std::string& message) {
      ++g_messages;
      std::cerr << "[validation] " << message << "\n";
      ADD_FAILURE() << "validation message: " << message;
    };
    auto created = Engine::create(options);
    if (!created.ok()) {
      std::cerr << "cannot create the test engine: " << created.error().message << "\n";
      std::abort();
    }
    return new Engine(std::move(created).value());
  }();
  return *engine;
}

std::uint64_t validation_messages_seen() { return g_messages.load(); }

void GpuTest::SetUp() {
  shared_engine();
  messages_before_ = g_messages.load();
}

void GpuTest::TearDown() {
  EXPECT_EQ(g_messages.load(), messages_before_) << "the validation layers reported messages";
}

CommandResult run_command(const std::string& command_line) {
  TempDir dir;
  const std::string out_path = dir.file("stdout"), err_path = dir.file("stderr");
  const std::string full = command_line + " >" + out_path + " 2>" + err_path + " </dev/null";
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  return r;
}

std::string cli_path() {
  const char* override_path = std::getenv("VKVOL_TEST_CLI");
  return override_path && *override_path ? override_path : VKVOL_CLI_PATH;
}

std::string shell_quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

CommandResult run_vkvol(const std::vector<std::string>& args) {
  std::string line = shell_quote(cli_path());
  for (const std::string& a : args) line += " " + shell_quote(a);
  return run_command(line);
}

const PlanTerm* plan_term(const RenderPlan& plan, const std::string& name) {
  for (const PlanTerm& t : plan.terms)
    if (t.name == name) return &t;
  return nullptr;
}

bool plan_has_buffer(const RenderPlan& plan, const std::string& name) {
  for (const PlanBuffer& b : plan.buffers)
    if (b.name == name) return true;
  return false;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace vkvol::test
