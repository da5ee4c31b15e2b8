// Result<T>: the value of a fallible call, or the Error that stopped it.
// No exception ever crosses the public API; every fallible entry point returns one of these.
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace vkvol {

enum class ErrorCode {
  InvalidArgument,  // a bad value from the caller (scene key, flag, dims)
  Io,               // a file could not be opened, read or written
  Parse,            // a file was read but its contents are malformed
  Unsupported,      // valid input that this build or device cannot handle
  DeviceLimit,      // the request exceeds a device limit (3D image size, memory)
  Vulkan,           // a Vulkan call failed; Error::vk_result holds its VkResult
  NoDevice,         // no Vulkan driver, or no device that can run vkvol
  Internal,         // a broken invariant inside vkvol
  Cancelled,        // the caller cancelled the call (RenderTask::cancel)
};

const char* to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Internal;
  std::string message;  // names the call, or the file and key, that failed
  int vk_result = 0;    // VkResult when code == Vulkan, else 0
};

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message), 0}; }

// Text from outside (file names, keys, arguments) made safe to print: control characters and
// bytes that are not valid UTF-8 become \xNN escapes. Idempotent. The engine's error messages
// already pass what they quote through it.
std::string printable(std::string_view text);

// A broken contract of the API (value() of an error, error() of a success, a voxel index out of
// range): the message goes to stderr and the process aborts, in every build type. No exception
// crosses the API.
[[noreturn]] void contract_violation(std::string_view what);

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // On an error these are a contract violation (check ok() first): they abort with its message.
  T& value() & { check(); return std::get<0>(v_); }
  const T& value() const& { check(); return std::get<0>(v_); }
  T&& value() && { check(); return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    if (ok()) contract_violation("Result::error() called on a success");
    return std::get<1>(v_);
  }

 private:
  void check() const {
    if (!ok()) contract_violation("Result::value() called on an error: " + std::get<1>(v_).message);
  }
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    if (ok_) contract_violation("Result::error() called on a success");
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace vkvol

#define VKVOL_CONCAT_INNER(a, b) a##b
#define VKVOL_CONCAT(a, b) VKVOL_CONCAT_INNER(a, b)

// Propagates the error of a Result<void> expression.
#define VKVOL_TRY(expr)                                      \
  do {                                                       \
    auto&& vkvol_try_result_ = (expr);                       \
    if (!vkvol_try_result_.ok()) return vkvol_try_result_.error(); \
  } while (0)

// Declares `lhs` from the value of a Result<T> expression, or propagates its error.
#define VKVOL_ASSIGN(lhs, expr) VKVOL_ASSIGN_IMPL(VKVOL_CONCAT(vkvol_assign_, __LINE__), lhs, expr)
#define VKVOL_ASSIGN_IMPL(tmp, lhs, expr)          \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return tmp.error();               \
  lhs = std::move(tmp).value()
