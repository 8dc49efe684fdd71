// vantage._core: the compiled half of `import vantage` (pybind11, for Debian's python3). Configs,
// missions, sweeps, maps and plugins; the package's __init__.py adds the readers of a run's files
// as numpy arrays. Everything that takes long releases the GIL, so a scorer written in Python can
// run inside a mission started from Python, and Ctrl-C stops a mission at its next safe point.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <boost/dll/runtime_symbol_info.hpp>
#include <chrono>
#include <filesystem>
#include <future>
#include <memory>

#include "vantage/build_info.hpp"
#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/experiments/report.hpp"
#include "vantage/experiments/sweep_plan.hpp"
#include "vantage/experiments/sweep_runner.hpp"
#include "vantage/experiments/viewer.hpp"
#include "vantage/mission.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/plugin_factory.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/version.hpp"
#include "vantage/world_model.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace vantage;

namespace {

// One registry for the process, never destroyed: plugin libraries (the python scorer's among
// them) stay loaded while the interpreter that may hold their objects lives.
const PluginRegistry& registry() {
  static const PluginRegistry* r = new PluginRegistry(PluginRegistry::defaultSearchPath());
  return *r;
}

// The `vantage` executable of the tree this module's core library came from (a sweep starts one
// per run): <prefix>/lib/libvantage_core.so -> <prefix>/bin/vantage.
std::string cliPath() {
  // Canonical: the loader may report the library through the RPATH ("vantage/../../../lib...").
  const fs::path core = fs::weakly_canonical(boost::dll::symbol_location(runMission).string());
  const fs::path cli = core.parent_path().parent_path() / "bin" / "vantage";
  if (!fs::exists(cli))
    throw Error("the vantage program is not at '" + cli.string() + "' beside the library '" + core.string() +
                "': a sweep starts one per run (install Vantage, or use the build tree's module)");
  return cli.string();
}

// {key: value} -> --set overrides: strings are YAML text as on the command line, anything else
// is written as JSON (which YAML reads).
std::vector<Override> overridesOf(const py::object& set, const py::object& seed) {
  std::vector<Override> out;
  if (!set.is_none()) {
    const py::object dumps = py::module_::import("json").attr("dumps");
    for (const auto& kv : py::cast<py::dict>(set)) {
      const auto key = py::cast<std::string>(kv.first);
      const py::handle v = kv.second;
      out.push_back({key, py::isinstance<py::str>(v) ? py::cast<std::string>(v) : py::cast<std::string>(dumps(v))});
    }
  }
  if (!seed.is_none()) {
    const auto s = py::cast<long long>(seed);
    if (s < 0) throw ConfigError("seed = " + std::to_string(s) + ": a seed is a count (0 or more)");
    out.push_back({"seed", std::to_string(s)});
  }
  return out;
}

using ConfigPtr = std::shared_ptr<MissionConfig>;
/// A numpy array of numbers taken as input (converted to C-ordered float64 where it is not).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using MapPtr = std::shared_ptr<WorldModel>;

// Runs `work` on a worker thread with the GIL released; the caller's thread keeps answering
// Python's signals: KeyboardInterrupt sets `stop` (the work ends at its next safe point) and is
// raised once the work returned.
template <class F>
auto interruptible(std::atomic<bool>& stop, F work) {
  auto done = std::async(std::launch::async, std::move(work));
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release release;
      if (done.wait_for(std::chrono::milliseconds(100)) == std::future_status::ready) break;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop.store(true);
      PyErr_Clear();
    }
  }
  auto result = done.get();
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return result;
}

std::vector<View> viewsOf(const Array& a) {
  if (a.ndim() != 2 || a.shape(1) != 5)
    throw ConfigError("views must be an array of shape (N, 5): x, y, z (m), yaw, tilt (rad), as in views.csv; got " +
                      std::to_string(a.ndim()) + " dimension(s)" +
                      (a.ndim() == 2 ? " of width " + std::to_string(a.shape(1)) : std::string()));
  std::vector<View> views;
  views.reserve(static_cast<std::size_t>(a.shape(0)));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    views.emplace_back(Eigen::Vector3d(r(i, 0), r(i, 1), r(i, 2)), r(i, 3), r(i, 4));
  return views;
}

py::array_t<double> arrayOf(const std::vector<View>& views) {
  py::array_t<double> out({static_cast<py::ssize_t>(views.size()), py::ssize_t{5}});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    w(k, 0) = views[i].position_m.x();
    w(k, 1) = views[i].position_m.y();
    w(k, 2) = views[i].position_m.z();
    w(k, 3) = views[i].yaw_rad;
    w(k, 4) = views[i].tilt_rad;
  }
  return out;
}

py::tuple boxOf(const Box3d& b) {
  return py::make_tuple(std::vector<double>{b.min().x(), b.min().y(), b.min().z()},
                        std::vector<double>{b.max().x(), b.max().y(), b.max().z()});
}

Box3d boxFrom(const std::vector<double>& lo, const std::vector<double>& hi) {
  if (lo.size() != 3 || hi.size() != 3) throw ConfigError("a box is two corners of 3 coordinates each");
  const Eigen::Vector3d a(lo[0], lo[1], lo[2]), b(hi[0], hi[1], hi[2]);
  if ((a.array() >= b.array()).any()) throw ConfigError("a box's first corner must lie below its second in x, y and z");
  return Box3d(a, b);
}

// A plugin config from Python: None (the config's own), a type name, or {"type": ..., params}.
PluginConfig pluginConfig(const PluginFactory& factory, const MissionConfig& cfg, Role role, const py::object& spec) {
  if (spec.is_none()) return cfg.role(role);
  if (py::isinstance<py::str>(spec)) return factory.config(role, py::cast<std::string>(spec));
  auto d = py::cast<py::dict>(spec);
  if (!d.contains("type"))
    throw ConfigError(std::string("a ") + toString(role) +
                      " given as a dict needs its 'type', e.g. {'type': 'entropy'}");
  py::dict params;
  for (const auto& kv : d)
    if (py::cast<std::string>(kv.first) != "type") params[kv.first] = kv.second;
  const auto yaml = py::cast<std::string>(py::module_::import("json").attr("dumps")(params));
  return factory.config(role, py::cast<std::string>(d["type"]), yaml);
}

// A role's plugin configured on the config's world over `map` (the mission's starting map when
// none): what a mission's first step would hold.
class PlanningSetup {
 public:
  PlanningSetup(ConfigPtr cfg, MapPtr map)
      : cfg_(std::move(cfg)), geometry_(worldGeometry(*cfg_)), map_(map ? std::move(map) : MapPtr(startMap(*cfg_))) {
    ctx_ = std::make_unique<PlanningContext>(*map_, geometry_.camera, geometry_.target, geometry_.workspace,
                                             geometry_.uav, cfg_->seed,
                                             cfg_->threads > 0 ? cfg_->threads : hardwareThreads(), cfg_->budget);
    ctx_->setUavView(geometry_.uav.start);
    factory_ = std::make_unique<PluginFactory>(registry(), *ctx_);
  }
  const PluginFactory& factory() const { return *factory_; }
  const MissionConfig& config() const { return *cfg_; }
  PlanningContext& context() { return *ctx_; }
  const MapPtr& map() const { return map_; }

 private:
  ConfigPtr cfg_;
  WorldGeometry geometry_;
  MapPtr map_;
  std::unique_ptr<PlanningContext> ctx_;
  std::unique_ptr<PluginFactory> factory_;
};

class PyScorer {
 public:
  PyScorer(ConfigPtr cfg, MapPtr map, const py::object& spec) : setup_(std::move(cfg), std::move(map)) {
    scorer_ = setup_.factory().scorer(pluginConfig(setup_.factory(), setup_.config(), Role::Scorer, spec));
  }
  py::array_t<double> score(const Array& views_in) {
    const std::vector<View> views = viewsOf(views_in);
    std::vector<double> scores(views.size());
    {
      py::gil_scoped_release release;
      scorer_->scoreBatch(views, scores);
    }
    return py::array_t<double>(static_cast<py::ssize_t>(scores.size()), scores.data());
  }
  const MapPtr& map() const { return setup_.map(); }

 private:
  PlanningSetup setup_;
  std::shared_ptr<Scorer> scorer_;
};

std::vector<Eigen::Vector3d> pointsOf(const Array& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw ConfigError(std::string(what) + " must be an array of shape (N, 3)");
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

View viewOf(const std::vector<double>& v, const char* what) {
  if (v.size() != 5) throw ConfigError(std::string(what) + " is a view: x, y, z (m), yaw, tilt (rad)");
  return View(Eigen::Vector3d(v[0], v[1], v[2]), v[3], v[4]);
}

// The collision checker, planner and optimizer a mission would hold, on the config's world and
// a map; the initializer's views are the context's initial views (planners use them as waypoints).
class PyRoles {
 public:
  PyRoles(ConfigPtr cfg, MapPtr map, const py::object& checker) : setup_(std::move(cfg), std::move(map)) {
    const PluginFactory& f = setup_.factory();
    setup_.context().setInitialViews(
        f.initializer(pluginConfig(f, setup_.config(), Role::Initializer, py::none()))->initialViews());
    collision_ = f.collisionChecker(pluginConfig(f, setup_.config(), Role::CollisionChecker, checker));
  }
  PlanningSetup& setup() { return setup_; }
  const CollisionChecker& collision() const { return *collision_; }

 private:
  PlanningSetup setup_;
  std::shared_ptr<CollisionChecker> collision_;
};

class PyCollisionChecker {
 public:
  PyCollisionChecker(ConfigPtr cfg, MapPtr map, const py::object& checker)
      : roles_(std::move(cfg), std::move(map), checker) {}
  py::array_t<bool> isFree(const Array& pts) const {
    const auto p = pointsOf(pts, "points");
    py::array_t<bool> out(static_cast<py::ssize_t>(p.size()));
    auto w = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < p.size(); ++i) w(static_cast<py::ssize_t>(i)) = roles_.collision().isFree(p[i]);
    return out;
  }
  py::array_t<bool> segmentFree(const Array& a_in, const Array& b_in) const {
    const auto a = pointsOf(a_in, "a"), b = pointsOf(b_in, "b");
    if (a.size() != b.size()) throw ConfigError("a and b must hold as many points");
    py::array_t<bool> out(static_cast<py::ssize_t>(a.size()));
    auto w = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < a.size(); ++i)
      w(static_cast<py::ssize_t>(i)) = roles_.collision().isSegmentFree(a[i], b[i]);
    return out;
  }

 private:
  PyRoles roles_;
};

class PyPathPlanner {
 public:
  PyPathPlanner(ConfigPtr cfg, MapPtr map, const py::object& planner, const py::object& checker)
      : roles_(std::move(cfg), std::move(map), checker) {
    const PluginFactory& f = roles_.setup().factory();
    planner_ = f.pathPlanner(pluginConfig(f, roles_.setup().config(), Role::PathPlanner, planner), roles_.collision());
  }
  py::dict plan(const std::vector<double>& start, const std::vector<double>& goal) {
    PlanRequest req;
    req.start = viewOf(start, "start");
    req.goal = viewOf(goal, "goal");
    PlanResult r;
    {
      py::gil_scoped_release release;
      r = planner_->plan(req);
    }
    py::dict d;
    d["status"] = toString(r.status);
    d["message"] = r.message;
    d["waypoints"] = arrayOf(r.waypoints);
    d["length_m"] = r.length_m;
    return d;
  }

 private:
  PyRoles roles_;
  std::shared_ptr<PathPlanner> planner_;
};

class PyOptimizer {
 public:
  PyOptimizer(ConfigPtr cfg, MapPtr map, const py::object& optimizer, const py::object& scorer)
      : roles_(std::move(cfg), std::move(map), py::none()) {
    const PluginFactory& f = roles_.setup().factory();
    scorer_ = f.scorer(pluginConfig(f, roles_.setup().config(), Role::Scorer, scorer));
    optimizer_ =
        f.optimizer(pluginConfig(f, roles_.setup().config(), Role::Optimizer, optimizer), *scorer_, roles_.collision());
  }
  py::dict optimize(const Array& initial_in, const std::vector<double>& scores) {
    const std::vector<View> initial = viewsOf(initial_in);
    if (scores.size() != initial.size()) throw ConfigError("one score per initial view");
    OptimizerResult r;
    {
      py::gil_scoped_release release;
      r = optimizer_->optimize(initial, scores);
    }
    std::vector<View> evaluated;
    std::vector<double> evaluated_scores;
    std::vector<std::string> kinds;
    for (const auto& e : r.evaluated) {
      evaluated.push_back(e.view);
      evaluated_scores.push_back(e.score);
      kinds.emplace_back(toString(e.kind));
    }
    py::dict d;
    d["status"] = toString(r.status);
    d["message"] = r.message;
    d["best"] = arrayOf({r.best}).attr("reshape")(5);
    d["best_score"] = r.best_score;
    d["seed_index"] = r.seed_index;
    d["evaluations"] = r.evaluations;
    d["evaluated"] = arrayOf(evaluated);
    d["evaluated_scores"] = evaluated_scores;
    d["evaluated_kinds"] = kinds;
    return d;
  }

 private:
  PyRoles roles_;
  std::shared_ptr<Scorer> scorer_;
  std::shared_ptr<Optimizer> optimizer_;
};

py::dict paramDict(const ParamSpec& s) {
  py::dict p;
  p["name"] = s.name;
  p["type"] = toString(s.type);
  p["unit"] = s.unit;
  p["doc"] = s.doc;
  p["default"] = s.type == ParamType::Plugin ? s.plugin_default
                 : s.default_value           ? formatValue(*s.default_value)
                                             : std::string("(unset)");
  if (s.min) p["min"] = *s.min;
  if (s.max) p["max"] = *s.max;
  if (!s.choices.empty()) p["choices"] = s.choices;
  return p;
}

std::string resolvedYaml(const MissionConfig& c) {
  YAML::Emitter e;
  e << c.resolved();
  return e.c_str();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "Vantage's compiled core (use the vantage package)";
  m.attr("__version__") = VANTAGE_VERSION_STRING;
  m.attr("git_describe") = vantage::gitDescribe();

  // Base first: pybind11 tries the translators of later registrations first.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<PluginError> plugin_error(m, "PluginError", error.ptr());
  static py::exception<IoError> io_error(m, "IoError", error.ptr());
  // pybind11 takes a function of std::exception_ptr by value.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const PluginError& e) {
      PyErr_SetString(plugin_error.ptr(), e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  m.def(
      "set_log_level",
      [](const std::string& level) {
        const auto l = spdlog::level::from_str(level);
        if (l == spdlog::level::off && level != "off")
          throw ConfigError("log level '" + level + "': expected trace, debug, info, warn, error or off");
        spdlog::set_level(l);
      },
      py::arg("level"), "How much Vantage logs to stderr: trace, debug, info (default), warn, error, off.");

  py::class_<MissionConfig, ConfigPtr>(m, "Config", "A validated mission config (vantage.load_config)")
      .def_property_readonly("name", [](const MissionConfig& c) { return c.name; })
      .def_property_readonly("seed", [](const MissionConfig& c) { return c.seed; })
      .def_property_readonly("source", [](const MissionConfig& c) { return c.source; })
      .def_property_readonly("threads", [](const MissionConfig& c) { return c.threads; })
      .def(
          "plugin",
          [](const MissionConfig& c, const std::string& role) {
            Role r;
            if (!parseRole(role, r)) throw ConfigError("unknown role '" + role + "'");
            return c.role(r).type;
          },
          py::arg("role"), "the plugin type filling a role, e.g. config.plugin('scorer')")
      .def("where", &MissionConfig::where, py::arg("key"), "file:line:col where a dotted key was given")
      .def("resolved_yaml", &resolvedYaml, "every section and plugin parameter with its value, as YAML text")
      .def("__repr__", [](const MissionConfig& c) {
        return "<vantage.Config '" + c.name + "' seed " + std::to_string(c.seed) + " from '" + c.source + "'>";
      });

  m.def(
      "load_config",
      [](const std::string& path, const py::object& set, const py::object& seed) {
        return ConfigPtr(std::make_shared<MissionConfig>(loadConfig(path, registry(), overridesOf(set, seed))));
      },
      py::arg("path"), py::arg("set") = py::none(), py::arg("seed") = py::none(),
      "Loads and validates a mission config; `set` overrides keys ({'scorer.sigma': 0.2}) as --set does.\n"
      "Raises vantage.ConfigError with file:line:col, the key and what was expected.");
  m.def(
      "parse_config",
      [](const std::string& text, const std::string& source, const py::object& set, const py::object& seed) {
        return ConfigPtr(
            std::make_shared<MissionConfig>(parseConfig(text, source, registry(), overridesOf(set, seed))));
      },
      py::arg("text"), py::arg("source") = "<string>", py::arg("set") = py::none(), py::arg("seed") = py::none(),
      "Validates a mission config given as YAML text.");
  m.def(
      "check",
      [](const ConfigPtr& c) {
        py::gil_scoped_release release;
        MissionCheck().check(*c, registry());
      },
      py::arg("config"),
      "What `vantage validate` checks beyond the YAML: loads the scene and meshes, configures every plugin.");

  m.def(
      "_run_mission",
      [](const ConfigPtr& c, const std::string& out, bool overwrite) {
        std::atomic<bool> stop{false};
        const MissionSummary s = interruptible(stop, [&] {
          RunOptions o;
          o.out_dir = out;
          o.overwrite = overwrite;
          o.stop = &stop;
          return runMission(*c, registry(), o);
        });
        return std::string(toString(s.status));
      },
      py::arg("config"), py::arg("out"), py::arg("overwrite") = false);

  m.def(
      "_sweep",
      [](const std::string& file, const std::string& out, int jobs, bool retry_failed, bool rerun_changed, bool quiet) {
        experiments::SweepOptions o;
        o.out_dir = out;
        o.jobs = jobs;
        o.retry_failed = retry_failed;
        o.rerun_changed = rerun_changed;
        o.quiet = quiet;
        o.program = cliPath();
        experiments::SweepOutcome r;
        {
          py::gil_scoped_release release;
          r = experiments::runSweep(experiments::loadSweep(file, registry()), o);
        }
        py::dict d;
        d["total"] = r.total;
        d["skipped"] = r.skipped;
        d["succeeded"] = r.succeeded;
        d["failed"] = r.failed;
        d["interrupted"] = r.interrupted;
        d["database"] = r.database;
        return d;
      },
      py::arg("file"), py::arg("out"), py::arg("jobs") = 0, py::arg("retry_failed") = false,
      py::arg("rerun_changed") = false, py::arg("quiet") = true);

  m.def(
      "report",
      [](const std::string& dir, bool html, bool plots) {
        experiments::ReportOptions o;
        o.html = html;
        o.plots = plots;
        o.registry = &registry();
        py::gil_scoped_release release;
        return experiments::writeReport(dir, o);
      },
      py::arg("dir"), py::arg("html") = false, py::arg("plots") = true,
      "As `vantage report DIR`: DIR/report/ (summary.md, plots; html=True also report.html, each run's\n"
      "view.html). Returns the Markdown table.");
  m.def(
      "view",
      [](const std::string& run_dir, const std::string& out) {
        experiments::ViewOptions o;
        o.out_file = out;
        py::gil_scoped_release release;
        return experiments::writeView(run_dir, registry(), o);
      },
      py::arg("run_dir"), py::arg("out") = "",
      "As `vantage view RUN_DIR`: writes the run's 3-D page (default RUN_DIR/view.html); returns its path.");

  m.def(
      "plugins",
      [](const py::object& role_filter) {
        py::list out;
        for (int r = 0; r < kRoleCount; ++r) {
          const Role role = static_cast<Role>(r);
          if (!role_filter.is_none() && py::cast<std::string>(role_filter) != toString(role)) continue;
          for (const PluginInfo* p : registry().plugins(role)) {
            py::dict d;
            d["name"] = p->name;
            d["role"] = toString(role);
            d["summary"] = p->summary;
            d["library"] = p->library;
            py::list params;
            for (const auto& s : p->schema.specs()) params.append(paramDict(s));
            d["params"] = params;
            out.append(d);
          }
        }
        return out;
      },
      py::arg("role") = py::none(), "Every plugin (or one role's): name, role, summary, library and parameters.");

  m.def(
      "geometry",
      [](const ConfigPtr& c) {
        const WorldGeometry g = worldGeometry(*c);
        py::dict d;
        d["target_box"] = boxOf(g.target_box);
        d["workspace"] = boxOf(g.workspace);
        d["start"] = arrayOf({g.uav.start});
        d["scene"] = g.scene ? py::cast(g.scene->name) : py::none();
        return d;
      },
      py::arg("config"), "The config's world: target box, workspace (two corners each) and the start view.");

  py::class_<WorldModel, MapPtr>(m, "Map", "An occupancy map (OctoMap), as a mission holds it")
      .def(py::init([](double resolution) {
             if (!(resolution > 0)) throw ConfigError("a map's resolution must be > 0 m");
             MapOptions o;
             o.resolution_m = resolution;
             return std::make_shared<WorldModel>(o);
           }),
           py::arg("resolution") = 0.025)
      .def_static(
          "read", [](const std::string& path) { return std::make_shared<WorldModel>(WorldModel::loadBinary(path)); },
          py::arg("path"), "Reads a .bt file (a run's map_final.bt).")
      .def_static(
          "start", [](const ConfigPtr& c) { return MapPtr(startMap(*c)); }, py::arg("config"),
          "The map a mission of `config` starts from (the environment prior inserted).")
      .def_property_readonly("resolution", &WorldModel::resolution)
      .def("write", &WorldModel::saveBinary, py::arg("path"), "Writes OctoMap's .bt format, atomically.")
      .def(
          "insert_cloud",
          [](WorldModel& map, const Array& pts, const std::vector<double>& origin) {
            if (origin.size() != 3) throw ConfigError("the sensor origin is 3 coordinates");
            std::vector<Eigen::Vector3f> p;
            p.reserve(static_cast<std::size_t>(pts.shape(0)));
            for (const auto& q : pointsOf(pts, "points")) p.push_back(q.cast<float>());
            py::gil_scoped_release release;
            map.insertCloud(p, Eigen::Vector3d(origin[0], origin[1], origin[2]), hardwareThreads());
          },
          py::arg("points"), py::arg("origin"),
          "Log-odds update along each ray from the sensor origin to each point (world frame, m).")
      .def(
          "set_cells",
          [](WorldModel& map, const Array& pts, const std::vector<double>& prob) {
            const auto p = pointsOf(pts, "points");
            if (prob.size() != p.size()) throw ConfigError("set_cells takes one probability per point");
            for (std::size_t i = 0; i < p.size(); ++i) {
              if (!(prob[i] >= 0 && prob[i] <= 1)) throw ConfigError("probabilities lie in [0, 1]");
              map.setCell(p[i], prob[i]);
            }
            map.finishEdits();
          },
          py::arg("points"), py::arg("probabilities"), "Sets the cells holding each point (clamped as the map clamps).")
      .def(
          "occupancy",
          [](const WorldModel& map, const Array& pts) {
            std::vector<double> out;
            for (const auto& p : pointsOf(pts, "points"))
              out.push_back(map.isObserved(p) ? map.occupancy(p) : std::numeric_limits<double>::quiet_NaN());
            return py::array_t<double>(static_cast<py::ssize_t>(out.size()), out.data());
          },
          py::arg("points"), "Occupancy probability at each point; NaN where the map never observed it.")
      .def(
          "dense",
          [](const WorldModel& map, const std::vector<double>& lo, const std::vector<double>& hi) {
            const OccupancyGrid g(map, boxFrom(lo, hi));
            py::array_t<float> out({g.nx(), g.ny(), g.nz()});
            auto w = out.mutable_unchecked<3>();
            const double res = g.resolution();
            for (int x = 0; x < g.nx(); ++x)
              for (int y = 0; y < g.ny(); ++y)
                for (int z = 0; z < g.nz(); ++z) {
                  float p = g.at(x, y, z);
                  // 0.5 is both "never observed" and a rare observed value: ask the map.
                  if (p == 0.5f && !map.isObserved(g.origin() + res * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5)))
                    p = std::numeric_limits<float>::quiet_NaN();
                  w(x, y, z) = p;
                }
            return py::make_tuple(out, std::vector<double>{g.origin().x(), g.origin().y(), g.origin().z()});
          },
          py::arg("lo"), py::arg("hi"),
          "The cells over a box (grown to whole cells) as a dense (nx, ny, nz) float32 array, a[ix, iy, iz];\n"
          "NaN where never observed. Returns (array, origin): cell (i, j, k) spans origin + resolution * [i, i+1).");

  py::class_<PyScorer>(m, "Scorer", "A scorer plugin configured on a config's world and a map")
      .def(py::init([](const ConfigPtr& c, const MapPtr& map, const py::object& scorer) {
             return std::make_unique<PyScorer>(c, map, scorer);
           }),
           py::arg("config"), py::arg("map") = MapPtr(), py::arg("scorer") = py::none(),
           "config: a vantage.Config; map: a vantage.Map (default: the map the mission starts from);\n"
           "scorer: None (the config's), a type name, or a dict {'type': ..., parameters}.")
      .def("score", &PyScorer::score, py::arg("views"),
           "Scores an (N, 5) array of views (x, y, z in m, yaw, tilt in rad: the columns of views.csv).")
      .def_property_readonly("map", &PyScorer::map);

  py::class_<PyCollisionChecker>(m, "CollisionChecker", "A collision checker plugin on a config's world and a map")
      .def(py::init([](const ConfigPtr& c, const MapPtr& map, const py::object& checker) {
             return std::make_unique<PyCollisionChecker>(c, map, checker);
           }),
           py::arg("config"), py::arg("map") = MapPtr(), py::arg("checker") = py::none(),
           "checker: None (the config's), a type name, or a dict {'type': ..., parameters}.")
      .def("is_free", &PyCollisionChecker::isFree, py::arg("points"),
           "Whether the UAV may be at each of an (N, 3) array of positions.")
      .def("segment_free", &PyCollisionChecker::segmentFree, py::arg("a"), py::arg("b"),
           "Whether the UAV may fly each straight segment a[i] -> b[i].");
  py::class_<PyPathPlanner>(m, "PathPlanner", "A path planner plugin with the config's collision checker")
      .def(py::init([](const ConfigPtr& c, const MapPtr& map, const py::object& planner, const py::object& checker) {
             return std::make_unique<PyPathPlanner>(c, map, planner, checker);
           }),
           py::arg("config"), py::arg("map") = MapPtr(), py::arg("planner") = py::none(),
           py::arg("checker") = py::none())
      .def("plan", &PyPathPlanner::plan, py::arg("start"), py::arg("goal"),
           "A path between two views (x, y, z, yaw, tilt): {status, message, waypoints (M, 5), length_m}.");
  py::class_<PyOptimizer>(m, "Optimizer", "An optimizer plugin with a scorer and the config's collision checker")
      .def(py::init([](const ConfigPtr& c, const MapPtr& map, const py::object& optimizer, const py::object& scorer) {
             return std::make_unique<PyOptimizer>(c, map, optimizer, scorer);
           }),
           py::arg("config"), py::arg("map") = MapPtr(), py::arg("optimizer") = py::none(),
           py::arg("scorer") = py::none())
      .def("optimize", &PyOptimizer::optimize, py::arg("initial"), py::arg("scores"),
           "From scored initial views (N, 5) to the best view: {status, best, best_score, seed_index,\n"
           "evaluations, evaluated (K, 5), evaluated_scores, evaluated_kinds, message}.");

  m.def(
      "initial_views",
      [](const ConfigPtr& c, const MapPtr& map, const py::object& initializer) {
        PlanningSetup setup(c, map);
        auto init = setup.factory().initializer(pluginConfig(setup.factory(), *c, Role::Initializer, initializer));
        return arrayOf(init->initialViews());
      },
      py::arg("config"), py::arg("map") = MapPtr(), py::arg("initializer") = py::none(),
      "The initializer's views (the config's, or another as for Scorer) as an (N, 5) array.");
}
