// Progress of long work: a bar redrawn in place on a terminal, a plain line per tenth of the work
// through a pipe, nothing when quiet; and the CLI's long commands report through it.
#include <gtest/gtest.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "progress.h"
#include "test_support.h"

namespace vkvol {
namespace {

using cli::Progress;

// What the Progress writes to std::cerr.
template <class Work>
std::string captured(Work work) {
  std::ostringstream out;
  std::streambuf* old = std::cerr.rdbuf(out.rdbuf());
  work();
  std::cerr.rdbuf(old);
  return out.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

TEST(Progress, PipeGetsAPlainLinePerTenth) {
  const std::string text = captured([] {
    Progress p("work", 100.0, {.quiet = false, .delay_seconds = 0.0, .tty = 0});
    for (int i = 1; i <= 100; ++i) p.update(i, "step");
  });
  EXPECT_EQ(count(text, "\n"), 10u) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("vkvol: work 100%"), std::string::npos) << text;
}

TEST(Progress, TerminalGetsOneBarRedrawnInPlace) {
  const std::string text = captured([] {
    Progress p("work", 4.0, {.quiet = false, .delay_seconds = 0.0, .tty = 1});
    for (int i = 1; i <= 4; ++i) p.update(i, "frame");
  });
  EXPECT_GE(count(text, "\r"), 2u) << "the first draw and the last, at least";
  EXPECT_EQ(count(text, "\n"), 1u) << "one line, ended when finished";
  EXPECT_NE(text.find("100%"), std::string::npos);
  EXPECT_NE(text.find("left"), std::string::npos) << "an estimate of the time left";
}

// No work done yet, no estimate; time spent on work outside the total (the bench's references)
// stays out of the estimate: after 1.2 s set aside, half the work done predicts ~0 s, not ~1 s.
TEST(Progress, EstimateStartsWithTheWorkAndLeavesOutTimeSetAside) {
  auto run = [](bool set_aside) {
    return captured([&] {
      Progress p("work", 2.0, {.quiet = false, .delay_seconds = 0.0, .tty = 0, .line_per_step = true});
      p.update(0.0, "references");
      const double started = p.seconds();
      while (p.seconds() - started < 1.2) usleep(50000);
      if (set_aside) p.set_aside(p.seconds() - started);
      p.update(1.0, "frames");
    });
  };
  const std::string counted = run(false), aside = run(true);
  const std::string first = counted.substr(0, counted.find('\n'));
  EXPECT_NE(first.find("s: references"), std::string::npos) << first;
  EXPECT_EQ(first.find("left"), std::string::npos) << "no estimate before any work is done: " << first;
  EXPECT_NE(counted.find(", ~1s left: frames"), std::string::npos) << counted;
  EXPECT_NE(aside.find(", ~0s left: frames"), std::string::npos) << aside;
}

TEST(Progress, QuietAndQuickWorkPrintNothing) {
  EXPECT_EQ(captured([] {
              Progress p("work", 10.0, {.quiet = true, .delay_seconds = 0.0, .tty = 1});
              for (int i = 1; i <= 10; ++i) p.update(i);
            }),
            "");
  EXPECT_EQ(captured([] {
              Progress p("work", 10.0, {.quiet = false, .delay_seconds = 60.0, .tty = 0});
              for (int i = 1; i <= 10; ++i) p.update(i);
            }),
            "");
}

// The CLI with stderr on a pseudo-terminal: what a user at a terminal sees.
std::string stderr_on_a_terminal(const std::vector<std::string>& args) {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    std::vector<std::string> argv_text = {test::cli_path()};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 60000) <= 0) break;
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has exited
    out.append(buf, std::size_t(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  return out;
}

// A CPU reference render reports its rows (--progress: from the start, however fast the machine)
// on a terminal as a bar, through a pipe as plain lines, and nothing with --quiet.
TEST(Progress, ReferenceRenderReportsOnATerminalAndThroughAPipe) {
  test::TempDir dir;
  const std::vector<std::string> args = {"render", "--volume", "demo:cloud?n=48", "--size", "96x96", "--reference",
                                         "--technique", "half-angle", "--progress", "-o", dir.file("r.png")};
  const std::string tty = stderr_on_a_terminal(args);
  EXPECT_NE(tty.find("vkvol: reference ["), std::string::npos) << tty;
  EXPECT_NE(tty.find("rows"), std::string::npos) << tty;
  EXPECT_NE(tty.find('\r'), std::string::npos) << tty;
  const auto piped = test::run_vkvol(args);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_NE(piped.err.find("vkvol: reference 100%"), std::string::npos) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos) << piped.err;
  std::vector<std::string> quiet = args;
  quiet.push_back("--quiet");
  const auto q = test::run_vkvol(quiet);
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.err, "");
}

// A GPU render reports its chunks (Engine::render_async) the same way, and writes the image the
// quiet (blocking) render writes.
TEST(Progress, GpuRenderReportsItsChunks) {
  test::TempDir dir;
  const std::vector<std::string> args = {"render", "--volume", "demo:cloud?n=48", "--size", "96x96",
                                         "--technique", "half-angle", "--progress", "-o", dir.file("p.exr")};
  const std::string tty = stderr_on_a_terminal(args);
  EXPECT_NE(tty.find("vkvol: render ["), std::string::npos) << tty;
  EXPECT_NE(tty.find('\r'), std::string::npos) << tty;
  const auto piped = test::run_vkvol(args);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_NE(piped.err.find("vkvol: render 100%"), std::string::npos) << piped.err;
  EXPECT_NE(piped.err.find("vkvol: render  50%"), std::string::npos) << "a line per tenth: " << piped.err;
  std::vector<std::string> quiet = args;
  quiet.back() = dir.file("q.exr");
  quiet.push_back("--quiet");
  const auto q = test::run_vkvol(quiet);
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.err, "");
  const auto a = read_exr(dir.file("p.exr")), b = read_exr(dir.file("q.exr"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(compare_images(*a, *b).rmse, 0.0);
}

}  // namespace
}  // namespace vkvol
