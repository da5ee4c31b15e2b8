#include "io/atomic_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

#include "util/text.h"
#include "vkvol/output.h"

namespace vkvol::io {
namespace {

Error write_error(const std::string& path, const std::string& why) {
  return make_error(ErrorCode::Io, "cannot write " + util::printable(path) + ": " + why);
}

// ---- Files this process created and has not finished: removed by a signal handler -----------

// Fixed storage, so remove_unfinished_writes needs neither locks nor allocation.
// Enough for a long turntable written all or nothing (write_image_sequence); untouched slots
// cost no memory.
constexpr std::size_t kSlots = 4096;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path to remove
  char path[kPathBytes];
};
std::array<Slot, kSlots> g_unfinished;

// Registers `path` for removal on a signal until the returned slot is released.
int register_unfinished(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_unfinished[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_unfinished[i].path, path.c_str(), path.size() + 1);
      g_unfinished[i].state.store(2);
      return int(i);
    }
  }
  return -1;  // more writes in flight than slots: that one is just not covered
}

void release_unfinished(int slot) {
  if (slot >= 0) g_unfinished[std::size_t(slot)].state.store(0);
}

// ---- Permissions -------------------------------------------------------------------------------

// The process umask, read without changing it (umask(2) can only set it).
mode_t current_umask() {
  static std::once_flag once;
  static mode_t mask = 022;
  std::call_once(once, [] {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Umask:", 0) == 0) {
        mask = mode_t(std::stoul(line.substr(6), nullptr, 8));
        return;
      }
    mask = ::umask(022);  // no /proc: read by setting, then put it back
    ::umask(mask);
  });
  return mask;
}

// ---- One output inside a transaction ---------------------------------------------------------

struct Staged {
  std::string path, temp, backup;
  int temp_slot = -1, backup_slot = -1;
  std::optional<struct stat> existing;  // what was at `path` before
  bool committed = false;
};

std::string sibling_name(const std::string& path, const char* kind) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  static thread_local std::mt19937 random{std::random_device{}()};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return (dir / ("." + target.filename().string() + "." + kind + "-" + std::to_string(::getpid()) + "-" +
                 std::to_string(counter++) + "-" + std::to_string(random() % 100000)))
      .string();
}

// An empty file, readable by the owner only while it is written, next to `path` so the final
// rename stays within one file system.
Result<void> create_temporary(Staged& s) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string name = sibling_name(s.path, "tmp");
    const int slot = register_unfinished(name);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd >= 0) {
      ::close(fd);
      s.temp = name;
      s.temp_slot = slot;
      return {};
    }
    const int err = errno;
    release_unfinished(slot);
    if (err != EEXIST) return write_error(s.path, std::strerror(err));
  }
  return write_error(s.path, "no free temporary name");
}

Result<void> write_one(Staged& s, const PendingOutput& output) {
  struct stat st {};
  if (::stat(s.path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) return write_error(s.path, "it exists and is not a regular file");
    s.existing = st;
  }
  VKVOL_TRY(create_temporary(s));
  VKVOL_TRY(output.write(s.temp));
  // The mode a finished file should have: the old file's, or a new file's under the umask.
  const mode_t mode = s.existing ? (s.existing->st_mode & 07777) : (0666 & ~current_umask());
  if (::chmod(s.temp.c_str(), mode) != 0) return write_error(s.path, std::strerror(errno));
  // Root overwriting another user's file keeps it theirs. Best effort: only root may chown, and
  // a file system without owners refuses, which changes nothing the user relies on.
  if (s.existing && ::geteuid() == 0 && ::chown(s.temp.c_str(), s.existing->st_uid, s.existing->st_gid) != 0) {
  }
  return {};
}

void discard(Staged& s) {
  if (!s.temp.empty()) ::unlink(s.temp.c_str());
  release_unfinished(s.temp_slot);
  s.temp.clear();
  s.temp_slot = -1;
}

// Puts every committed path back as it was: the old file from its backup, or nothing.
void roll_back(std::vector<Staged>& staged) {
  for (auto it = staged.rbegin(); it != staged.rend(); ++it) {
    Staged& s = *it;
    if (s.committed) {
      if (!s.backup.empty()) ::rename(s.backup.c_str(), s.path.c_str());
      else ::unlink(s.path.c_str());
    } else if (!s.backup.empty()) {
      ::unlink(s.backup.c_str());
    }
    release_unfinished(s.backup_slot);
    discard(s);
  }
}

}  // namespace

Result<void> commit_outputs(std::span<const PendingOutput> outputs) {
  std::vector<Staged> staged(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    staged[i].path = outputs[i].path;
    if (auto r = write_one(staged[i], outputs[i]); !r.ok()) {
      roll_back(staged);
      return r;
    }
  }
  // Every file is complete; now they replace their targets. A target that existed is kept as a
  // hard link first, so a rename failing half-way can restore it.
  for (Staged& s : staged) {
    if (s.existing) {
      const std::string backup = sibling_name(s.path, "old");
      s.backup_slot = register_unfinished(backup);
      if (::link(s.path.c_str(), backup.c_str()) == 0) s.backup = backup;
    }
    if (::rename(s.temp.c_str(), s.path.c_str()) != 0) {
      const int err = errno;
      roll_back(staged);
      return write_error(s.path, std::strerror(err));
    }
    s.committed = true;
    release_unfinished(s.temp_slot);
    s.temp_slot = -1;
    s.temp.clear();
  }
  for (Staged& s : staged) {
    if (!s.backup.empty()) ::unlink(s.backup.c_str());
    release_unfinished(s.backup_slot);
  }
  return {};
}

}  // namespace vkvol::io

namespace vkvol {

void remove_unfinished_writes() noexcept {
  for (io::Slot& slot : io::g_unfinished)
    if (slot.state.load() == 2) ::unlink(slot.path);
}

Result<void> write_text_file(const std::string& path, std::string_view text) {
  const io::PendingOutput output{path, [&](const std::string& temporary) -> Result<void> {
                                   std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
                                   out.write(text.data(), std::streamsize(text.size()));
                                   out.flush();
                                   if (!out) return io::write_error(path, "the write failed (disk full?)");
                                   return {};
                                 }};
  return io::commit_outputs(std::span(&output, 1));
}

}  // namespace vkvol
