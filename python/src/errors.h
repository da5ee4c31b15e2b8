// vkvol's errors as Python exceptions: one class per ErrorCode under vkvol.Error, raised with the
// engine's one-line message.
#pragma once

#include <utility>

#include <nanobind/nanobind.h>

#include "vkvol/result.h"

namespace vkvol::python {

// Thrown inside the binding (possibly without the GIL); the translator registered by
// register_errors raises the Python class of its code.
struct EngineError {
  Error error;
};

void register_errors(nanobind::module_& module);

[[noreturn]] inline void raise(ErrorCode code, std::string message) { throw EngineError{make_error(code, std::move(message))}; }

template <class T>
T unwrap(Result<T> result) {
  if (!result.ok()) throw EngineError{result.error()};
  return std::move(result).value();
}
inline void unwrap(const Result<void>& result) {
  if (!result.ok()) throw EngineError{result.error()};
}

}  // namespace vkvol::python
