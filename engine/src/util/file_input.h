// Reading input files without trusting them: only regular files are opened (a FIFO, a device or a
// directory is refused before a byte is read, so nothing blocks or streams forever), and whole-file
// reads have a stated size limit. Every loader and every JSON reader goes through here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "vkvol/result.h"

namespace vkvol::util {

// JSON files (scenes, transfer functions) larger than this are refused before they are read;
// the largest real scene is a few KiB.
inline constexpr std::uint64_t kMaxJsonBytes = 16ull << 20;

// An open regular file, read by offset. Move-only; closes on destruction.
class InputFile {
 public:
  // `what` names the file's role in messages ("volume", "scene file", "data file").
  static Result<InputFile> open(const std::string& path, std::string_view what);

  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }

  // Reads up to out.size() bytes at `offset`; returns how many were read (fewer only at the end).
  Result<std::size_t> read_some(std::uint64_t offset, std::span<std::byte> out) const;
  // Reads exactly out.size() bytes at `offset`, or fails naming the shortfall.
  Result<void> read_exact(std::uint64_t offset, std::span<std::byte> out) const;
  // The bytes [offset, offset + max_bytes) or up to the end, whichever is shorter.
  Result<std::string> read_text(std::uint64_t offset, std::uint64_t max_bytes) const;

 private:
  InputFile(int fd, std::string path, std::uint64_t size) : fd_(fd), path_(std::move(path)), size_(size) {}
  int fd_ = -1;
  std::string path_;
  std::uint64_t size_ = 0;
};

// Fails unless `path` names a regular file (or, with allow_directory, a directory), for paths
// handed to a third-party reader that opens them itself.
Result<void> require_regular_file(const std::string& path, std::string_view what, bool allow_directory = false);

// The whole file as text, refused when larger than `max_bytes` or when it holds a NUL byte
// (text after one would be silently dropped by C-string consumers).
Result<std::string> read_text_file(const std::string& path, std::string_view what,
                                   std::uint64_t max_bytes = kMaxJsonBytes);

}  // namespace vkvol::util
