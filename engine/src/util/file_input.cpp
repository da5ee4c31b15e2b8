#include "util/file_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "util/text.h"

namespace vkvol::util {
namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

Error not_regular(const std::string& path, std::string_view what, mode_t mode) {
  return make_error(ErrorCode::Io, "cannot read " + std::string(what) + " '" + printable(path) + "': it is " +
                                       kind_of(mode) + "; vkvol reads only regular files");
}

Error open_failed(const std::string& path, std::string_view what, int err) {
  return make_error(ErrorCode::Io,
                    "cannot open " + std::string(what) + " '" + printable(path) + "': " + std::strerror(err));
}

}  // namespace

Result<InputFile> InputFile::open(const std::string& path, std::string_view what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer. It has no effect
  // on the reads of a regular file, the only kind kept.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return open_failed(path, what, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return open_failed(path, what, err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return not_regular(path, what, st.st_mode);
  }
  return InputFile(fd, path, std::uint64_t(st.st_size));
}

InputFile::InputFile(InputFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)), size_(other.size_) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    size_ = other.size_;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::size_t> InputFile::read_some(std::uint64_t offset, std::span<std::byte> out) const {
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::pread(fd_, out.data() + done, out.size() - done, off_t(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return make_error(ErrorCode::Io, "cannot read '" + printable(path_) + "': " + std::strerror(errno));
    }
    if (n == 0) break;
    done += std::size_t(n);
  }
  return done;
}

Result<void> InputFile::read_exact(std::uint64_t offset, std::span<std::byte> out) const {
  VKVOL_ASSIGN(const std::size_t n, read_some(offset, out));
  if (n != out.size())
    return make_error(ErrorCode::Parse, printable(path_) + ": truncated: expected " + std::to_string(out.size()) +
                                            " bytes at offset " + std::to_string(offset) + ", the file holds " +
                                            std::to_string(n));
  return {};
}

Result<std::string> InputFile::read_text(std::uint64_t offset, std::uint64_t max_bytes) const {
  const std::uint64_t available = size_ > offset ? size_ - offset : 0;
  std::string text(std::size_t(std::min(available, max_bytes)), '\0');
  VKVOL_ASSIGN(const std::size_t n, read_some(offset, std::as_writable_bytes(std::span(text))));
  text.resize(n);
  return text;
}

Result<void> require_regular_file(const std::string& path, std::string_view what, bool allow_directory) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return open_failed(path, what, errno);
  if (S_ISREG(st.st_mode) || (allow_directory && S_ISDIR(st.st_mode))) return {};
  return not_regular(path, what, st.st_mode);
}

Result<std::string> read_text_file(const std::string& path, std::string_view what, std::uint64_t max_bytes) {
  VKVOL_ASSIGN(const InputFile file, InputFile::open(path, what));
  if (file.size() > max_bytes)
    return make_error(ErrorCode::Io, std::string(what) + " '" + printable(path) + "' is " +
                                         std::to_string(file.size()) + " bytes, over the limit of " +
                                         std::to_string(max_bytes) + " bytes for such files");
  VKVOL_ASSIGN(std::string text, file.read_text(0, max_bytes));
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    return make_error(ErrorCode::Parse, printable(path) + ": holds a NUL byte at offset " + std::to_string(nul) +
                                            "; a " + std::string(what) + " must be text");
  return text;
}

}  // namespace vkvol::util
