// A scorer whose gain is a Python function. The rays are cast here, in C++, on the mission's
// threads; per batch the function receives numpy arrays of every target cell the rays reach
// (probability, view, ray) and returns one score per view, so a vectorised gain, or a learned
// model, scores a batch in one call instead of one per voxel.
#include <dlfcn.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/information.hpp"
#include "vantage/parallel.hpp"

namespace py = pybind11;

namespace vantage::scorer {

namespace {

// One interpreter per process, never finalised (numpy cannot be initialised twice). Its signal
// handlers stay off: Ctrl-C is the mission's. The GIL is released once set up, so that missions
// on several threads (a sweep's jobs) each take it for their calls.
void startPython() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized()) return;  // a host that is Python already
    if (!dlopen(VANTAGE_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL))
      throw PluginError(std::string("python scorer: cannot load ") + VANTAGE_LIBPYTHON + ": " + dlerror());
    py::initialize_interpreter(false);
    PyEval_SaveThread();
    // The interpreter outlives any registry (it is never finalised) and holds pybind11's
    // internals, whose code is this library's: keep the library loaded until the process ends.
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&startPython), &self) && self.dli_fname)
      dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  });
}

/// The Python exception being handled, with its traceback, as the user's own Python prints it.
std::string describe(py::error_already_set& e) {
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

// Records the counted cells of one view's rays, in ray order; scores nothing itself.
struct CellRecorder {
  static constexpr bool kCountedOnly = true;
  std::vector<float>* p;
  std::vector<std::int32_t>* ray;
  std::int32_t r = -1;
  void beginRay() { ++r; }
  double cell(std::size_t, float prob, bool counted) {
    if (counted) p->push_back(prob), ray->push_back(r);
    return 0.0;
  }
  double endRay(bool) { return 0.0; }
  double finishView(double s) { return s; }
};

}  // namespace

class PythonScorer : public RayCastingScorer<PythonScorer> {
 public:
  static void declareParameters(ParamBinder<PythonScorer>& p) {
    p.add("module", &PythonScorer::module_, "the Python module defining the gain (imported by name)");
    p.add("function", &PythonScorer::function_,
          "its function: f(p, view, ray, n_views) -> n_views scores (numpy arrays; see its README)");
    p.add("path", &PythonScorer::path_, "folder put first on sys.path to find the module ('' = the current folder)");
    declareRayParameters(p);
    p.require(
        "module names a Python module (e.g. my_gain)",
        [](const PythonScorer& s) { return s.module_ && validName(*s.module_); }, &PythonScorer::module_);
  }

  ~PythonScorer() override {
    if (!function_obj_) return;
    py::gil_scoped_acquire gil;
    function_obj_.reset();
  }

  void configureKernel(const PlanningContext&) {
    startPython();
    py::gil_scoped_acquire gil;
    try {
      const std::string dir = path_.empty() ? std::filesystem::current_path().string()
                                            : std::filesystem::absolute(path_).lexically_normal().string();
      py::list sys_path = py::module_::import("sys").attr("path");
      if (!sys_path.contains(dir)) sys_path.insert(0, dir);
      py::module_ m = py::module_::import(module_->c_str());
      if (!py::hasattr(m, function_.c_str()))
        throw PluginError("python scorer: module '" + *module_ + "' (" +
                          py::str(m.attr("__file__")).cast<std::string>() + ") has no function '" + function_ + "'");
      py::object f = m.attr(function_.c_str());
      if (!PyCallable_Check(f.ptr()))
        throw PluginError("python scorer: " + *module_ + "." + function_ + " is not callable");
      function_obj_ = std::make_unique<py::object>(std::move(f));
    } catch (py::error_already_set& e) {
      throw PluginError("python scorer: cannot import '" + *module_ + "' (searched first in " +
                        (path_.empty() ? std::string("the current folder") : path_) + "):\n" + describe(e));
    }
  }

  /// Unused: scoreBatch hands the cells to Python instead of summing a kernel.
  auto kernel() const {
    return voxelKernel([](float) { return 0.0; });
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    // The reference engine reads OctoMap; the snapshot then only names the cells.
    const OccupancyGrid& grid = caster_.snapshot(ctx_->map(), views);
    const std::size_t n = views.size();
    std::vector<std::vector<float>> p(n);
    std::vector<std::vector<std::int32_t>> ray(n);
    const bool reference = caster_.engine() == ViewRayCaster::Engine::Reference;
    parallelFor(n, ctx_->threads(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const CellRecorder record{&p[i], &ray[i]};
        if (reference)
          caster_.scoreViewReference(ctx_->map(), views[i], record);
        else
          caster_.scoreView(grid, views[i], record);
      }
    });
    std::size_t cells = 0;
    for (const auto& v : p) cells += v.size();

    py::gil_scoped_acquire gil;
    try {
      const auto count = py::ssize_t(cells);
      py::array_t<float> pa(count);
      py::array_t<std::int32_t> va(count), ra(count);
      float* pp = pa.mutable_data();
      std::int32_t* vp = va.mutable_data();
      std::int32_t* rp = ra.mutable_data();
      for (std::size_t i = 0; i < n; ++i) {
        // std::copy, not memcpy: a view whose rays miss the target has empty buffers, and
        // memcpy from their null data() is undefined (UBSan found it).
        std::copy(p[i].begin(), p[i].end(), pp);
        std::copy(ray[i].begin(), ray[i].end(), rp);
        std::fill(vp, vp + p[i].size(), std::int32_t(i));
        pp += p[i].size(), rp += ray[i].size(), vp += p[i].size();
      }
      py::object out = (*function_obj_)(pa, va, ra, n);
      const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
      if (!arr || arr.ndim() != 1 || std::size_t(arr.shape(0)) != n)
        throw PluginError("python scorer: " + *module_ + "." + function_ + " returned " +
                          py::repr(out).cast<std::string>().substr(0, 200) + "; expected " + std::to_string(n) +
                          " scores, one per view (a 1-D array of numbers)");
      const double* s = arr.data();
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s[i]) || s[i] < 0)
          throw PluginError("python scorer: " + *module_ + "." + function_ + " gave view " + std::to_string(i) +
                            " the score " + std::to_string(s[i]) + "; scores are finite and >= 0");
        scores[i] = s[i];
      }
    } catch (py::error_already_set& e) {
      throw PluginError("python scorer: " + *module_ + "." + function_ + " raised:\n" + describe(e));
    }
  }

 private:
  static bool validName(const std::string& s) {
    if (s.empty()) return false;
    for (char c : s)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
    return !std::isdigit(static_cast<unsigned char>(s[0]));
  }

  std::optional<std::string> module_;
  std::string function_ = "score", path_;
  std::unique_ptr<py::object> function_obj_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(python, vantage::scorer::PythonScorer,
                      "a gain written in Python: numpy arrays of the cells each view's rays reach, per batch")
