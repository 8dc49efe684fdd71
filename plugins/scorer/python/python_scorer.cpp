// A scorer whose gain is a Python function. The rays are cast here, in C++, on the mission's
// threads; per batch the function receives numpy arrays of every target cell the rays reach
// (probability, view, ray) and returns one score per view, so a vectorised gain, or a learned
// model, scores a batch in one call instead of one per voxel.
#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "python_host.hpp"
#include "vantage/errors.hpp"
#include "vantage/information.hpp"
#include "vantage/parallel.hpp"

namespace py = pybind11;

namespace vantage::scorer {

namespace {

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
        [](const PythonScorer& s) { return s.module_ && python::validModuleName(*s.module_); }, &PythonScorer::module_);
  }

  ~PythonScorer() override {
    if (!function_obj_) return;
    py::gil_scoped_acquire gil;
    function_obj_.reset();
  }

  void configureKernel(const PlanningContext&) {
    python::start("python scorer");
    py::gil_scoped_acquire gil;
    function_obj_ = std::make_unique<py::object>(python::importFunction("python scorer", *module_, function_, path_));
  }

  /// Unused: scoreBatch hands the cells to Python instead of summing a kernel.
  auto kernel() const {
    return voxelKernel([](float) { return 0.0; });
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    // The reference engine reads OctoMap; the snapshot then only names the cells.
    const OccupancyGrid& grid = caster_.snapshot(ctx_->map(), views, ctx_->threads());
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
      throw PluginError("python scorer: " + *module_ + "." + function_ + " raised:\n" + python::describe(e));
    }
  }

 private:
  std::optional<std::string> module_;
  std::string function_ = "score", path_;
  std::unique_ptr<py::object> function_obj_;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(python, vantage::scorer::PythonScorer,
                      "a gain written in Python: numpy arrays of the cells each view's rays reach, per batch")
