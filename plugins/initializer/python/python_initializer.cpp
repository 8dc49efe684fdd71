// An initializer whose views come from a Python function: a sampling rule or a learned model
// proposes the candidates, Vantage scores, optimises and flies them.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "python_host.hpp"
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/initializer.hpp"

namespace py = pybind11;

namespace vantage::initializer {

class PythonInitializer : public Initializer {
 public:
  static void declareParameters(ParamBinder<PythonInitializer>& p) {
    p.add("module", &PythonInitializer::module_, "the Python module proposing the views (imported by name)");
    p.add("function", &PythonInitializer::function_,
          "its function: f(world) -> an (N, 5) array of views x, y, z (m), yaw, tilt (rad); see its README");
    p.add("path", &PythonInitializer::path_,
          "folder put first on sys.path to find the module ('' = the current folder)");
    p.require(
        "module names a Python module (e.g. my_views)",
        [](const PythonInitializer& s) { return s.module_ && python::validModuleName(*s.module_); },
        &PythonInitializer::module_);
  }

  ~PythonInitializer() override {
    if (!function_obj_) return;
    py::gil_scoped_acquire gil;
    function_obj_.reset();
  }

  void configure(const PlanningContext& ctx) override {
    ctx_ = &ctx;
    python::start("python initializer");
    py::gil_scoped_acquire gil;
    function_obj_ =
        std::make_unique<py::object>(python::importFunction("python initializer", *module_, function_, path_));
  }

  std::vector<View> initialViews() override {
    const std::string who = "python initializer: " + *module_ + "." + function_;
    py::gil_scoped_acquire gil;
    try {
      auto vec = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
      const TargetObject& t = ctx_->target().object();
      const View& s = ctx_->uav().start;
      py::dict world;
      world["target_center"] = vec(t.center_m);
      world["target_radius_m"] = t.radius_m;
      world["target_height_m"] = t.height_m;
      world["target_box"] = py::make_tuple(vec(ctx_->target().box().min()), vec(ctx_->target().box().max()));
      world["workspace"] = py::make_tuple(vec(ctx_->workspace().min()), vec(ctx_->workspace().max()));
      world["start"] = std::vector<double>{s.position_m.x(), s.position_m.y(), s.position_m.z(), s.yaw_rad, s.tilt_rad};
      world["uav_radius_m"] = ctx_->uav().radius_m;
      world["seed"] = ctx_->seedFor(*this);
      py::object out = (*function_obj_)(world);
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
      if (!a || a.ndim() != 2 || a.shape(1) != 5 || a.shape(0) < 1)
        throw PluginError(who + " returned " + py::repr(out).cast<std::string>().substr(0, 200) +
                          "; expected an (N, 5) array of views, N >= 1: x, y, z (m), yaw, tilt (rad)");
      std::vector<View> views;
      const auto r = a.unchecked<2>();
      for (py::ssize_t i = 0; i < a.shape(0); ++i) {
        for (int k = 0; k < 5; ++k)
          if (!std::isfinite(r(i, k)))
            throw PluginError(who + " gave view " + std::to_string(i) + " a non-finite value in column " +
                              std::to_string(k) + "; views are finite");
        views.emplace_back(Eigen::Vector3d(r(i, 0), r(i, 1), r(i, 2)), r(i, 3), r(i, 4));
      }
      return views;
    } catch (py::error_already_set& e) {
      throw PluginError(who + " raised:\n" + python::describe(e));
    }
  }

 private:
  const PlanningContext* ctx_ = nullptr;
  std::optional<std::string> module_;
  std::string function_ = "views", path_;
  std::unique_ptr<py::object> function_obj_;
};

}  // namespace vantage::initializer

VANTAGE_EXPORT_INITIALIZER(python, vantage::initializer::PythonInitializer,
                           "views proposed by a Python function of the world (a sampling rule, a learned model)")
