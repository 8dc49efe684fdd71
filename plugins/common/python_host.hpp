#pragma once
// What the plugins written in Python share (the python scorer, the python initializer): Debian's
// interpreter embedded once per process, their module's function imported from a folder, and a
// Python error turned into the message with its traceback. Built by vantage_add_python_plugin
// (plugins/CMakeLists.txt), which names libpython in VANTAGE_LIBPYTHON.
#include <dlfcn.h>
#include <pybind11/embed.h>

#include <cctype>
#include <filesystem>
#include <mutex>
#include <string>

#include "vantage/errors.hpp"

namespace vantage::python {

namespace py = pybind11;

/// Starts the interpreter unless the host is Python already. One per process, never finalised
/// (numpy cannot be initialised twice); its signal handlers stay off (Ctrl-C is the mission's);
/// the GIL is released once set up, so missions on several threads each take it for their
/// calls. `who` names the plugin in errors. Inline with hidden visibility: each plugin library
/// has its own copy, so the address below is in the library that calls it.
inline void start(const char* who) {
  static std::once_flag once;
  std::call_once(once, [who] {
    // The interpreter outlives any registry and holds objects whose code is this library's
    // (pybind11's internals and types): keep the library loaded until the process ends, whoever
    // started the interpreter (another python plugin, or python3 importing vantage).
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&start), &self) && self.dli_fname)
      dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    if (Py_IsInitialized()) return;
    if (!dlopen(VANTAGE_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL))
      throw PluginError(std::string(who) + ": cannot load " + VANTAGE_LIBPYTHON + ": " + dlerror());
    py::initialize_interpreter(false);
    PyEval_SaveThread();
  });
}

/// The Python exception being handled, with its traceback, as the user's own Python prints it.
inline std::string describe(py::error_already_set& e) {
  try {
    py::object lines = py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
    std::string out;
    for (const auto& l : lines) out += l.cast<std::string>();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  } catch (const std::exception&) {
    return e.what();
  }
}

/// A dotted Python module name (my_gain, pkg.gain).
inline bool validModuleName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  return !std::isdigit(static_cast<unsigned char>(s[0]));
}

/// module.function, imported with `path` first on sys.path ("" = the current folder). Call with
/// the GIL held; throws PluginError naming `who`, the module and what went wrong.
inline py::object importFunction(const char* who, const std::string& module, const std::string& function,
                                 const std::string& path) {
  try {
    const std::string dir = path.empty() ? std::filesystem::current_path().string()
                                         : std::filesystem::absolute(path).lexically_normal().string();
    py::list sys_path = py::module_::import("sys").attr("path");
    if (!sys_path.contains(dir)) sys_path.insert(0, dir);
    py::module_ m = py::module_::import(module.c_str());
    if (!py::hasattr(m, function.c_str()))
      throw PluginError(std::string(who) + ": module '" + module + "' (" +
                        py::str(m.attr("__file__")).cast<std::string>() + ") has no function '" + function + "'");
    py::object f = m.attr(function.c_str());
    if (!PyCallable_Check(f.ptr()))
      throw PluginError(std::string(who) + ": " + module + "." + function + " is not callable");
    return f;
  } catch (py::error_already_set& e) {
    throw PluginError(std::string(who) + ": cannot import '" + module + "' (searched first in " +
                      (path.empty() ? std::string("the current folder") : path) + "):\n" + describe(e));
  }
}

}  // namespace vantage::python
