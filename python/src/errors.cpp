#include "errors.h"

#include <array>
#include <exception>

namespace nb = nanobind;

namespace vkvol::python {
namespace {

struct ErrorClass {
  ErrorCode code;
  const char* name;
  PyObject* builtin;  // a built-in base beside vkvol.Error, so `except ValueError` catches bad values
  const char* doc;
};

// Indexed by ErrorCode.
std::array<PyObject*, 9> g_classes{};

}  // namespace

void register_errors(nb::module_& module) {
  const ErrorClass classes[] = {
      {ErrorCode::InvalidArgument, "InvalidArgumentError", PyExc_ValueError, "A bad value from the caller: an array, a key, a setting."},
      {ErrorCode::Io, "IoError", PyExc_OSError, "A file could not be opened, read or written."},
      {ErrorCode::Parse, "ParseError", PyExc_ValueError, "A file was read but its contents are malformed."},
      {ErrorCode::Unsupported, "UnsupportedError", nullptr, "Valid input this build or device cannot handle."},
      {ErrorCode::DeviceLimit, "DeviceLimitError", nullptr, "The request exceeds a device limit (3D image size, memory)."},
      {ErrorCode::Vulkan, "VulkanError", nullptr, "A Vulkan call failed; vk_result holds its VkResult."},
      {ErrorCode::NoDevice, "NoDeviceError", nullptr, "No Vulkan driver, or no device that can run vkvol."},
      {ErrorCode::Internal, "InternalError", nullptr, "A broken invariant inside vkvol (please report it)."},
      {ErrorCode::Cancelled, "CancelledError", nullptr, "The render was cancelled."},
  };
  PyObject* base = PyErr_NewExceptionWithDoc(
      "vkvol.Error", "Base of every error vkvol raises; `code` names its kind, str() is the engine's message.",
      PyExc_Exception, nullptr);
  if (!base) throw nb::python_error();
  module.attr("Error") = nb::handle(base);
  for (const ErrorClass& c : classes) {
    const std::string qualified = std::string("vkvol.") + c.name;
    nb::object bases = c.builtin ? nb::steal(PyTuple_Pack(2, base, c.builtin)) : nb::steal(PyTuple_Pack(1, base));
    PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), c.doc, bases.ptr(), nullptr);
    if (!cls) throw nb::python_error();
    g_classes[std::size_t(c.code)] = cls;  // one reference kept for the life of the process
    module.attr(c.name) = nb::handle(cls);
  }

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const EngineError& e) {
      PyObject* cls = g_classes[std::size_t(e.error.code)];
      nb::object value = nb::steal(PyObject_CallFunction(cls, "s", e.error.message.c_str()));
      if (!value.is_valid()) return;  // the call set its own exception
      value.attr("code") = to_string(e.error.code);
      value.attr("vk_result") = e.error.vk_result;
      PyErr_SetObject(cls, value.ptr());
    }
  });
}

}  // namespace vkvol::python
