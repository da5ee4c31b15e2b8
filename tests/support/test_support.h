// Shared helpers for the test binaries.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "vkvol/diagnostics.h"
#include "vkvol/engine.h"
#include "vkvol/render_plan.h"

namespace vkvol::test {

// A fresh directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// One Engine per test binary, created with validation (and synchronization validation) on.
// Every validation message is recorded; GpuTest fails the test that produced one.
Engine& shared_engine();
std::uint64_t validation_messages_seen();

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  Engine& engine() { return shared_engine(); }

 private:
  std::uint64_t messages_before_ = 0;
};

// Runs a command line through /bin/sh, capturing stderr and stdout; returns the exit status.
struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};
CommandResult run_command(const std::string& command_line);
// The vkvol binary under test: $VKVOL_TEST_CLI if set (to run the CLI tests against another
// build, e.g. an older commit), else the one built with the tests.
std::string cli_path();
// `arg` single-quoted for /bin/sh.
std::string shell_quote(const std::string& arg);
// The vkvol CLI with these arguments, each single-quoted for /bin/sh ('?' in demo specs would
// otherwise glob).
CommandResult run_vkvol(const std::vector<std::string>& args);

// The plan's term or buffer of this name; null / false when it has none.
const PlanTerm* plan_term(const RenderPlan& plan, const std::string& name);
bool plan_has_buffer(const RenderPlan& plan, const std::string& name);

// A whole file as text; empty when it cannot be read.
std::string read_text(const std::filesystem::path& path);

}  // namespace vkvol::test
