// The mission loop: the stages of stages.hpp in order, and the run's summary.
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <iterator>
#include <stdexcept>

#include "stages.hpp"
#include "vantage/errors.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"

namespace fs = std::filesystem;

namespace vantage {

std::array<std::size_t, 5> scoreBuckets(const std::vector<double>& scores) {
  std::array<std::size_t, 5> b{};
  double mx = 0;
  for (double s : scores) mx = std::max(mx, s);
  for (double s : scores) {
    if (s <= 0.0)
      ++b[0];
    else if (s <= 0.5 * mx)
      ++b[1];
    else if (s <= 0.75 * mx)
      ++b[2];
    else if (s <= 0.9 * mx)
      ++b[3];
    else
      ++b[4];
  }
  return b;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Every log line of the run also goes to its log.txt (debug and above), in each folder of the runs
// that share a flight; the console keeps the level the user chose.
class RunLog {
 public:
  explicit RunLog(const std::vector<std::string>& dirs) : previous_(spdlog::default_logger()) {
    std::vector<spdlog::sink_ptr> sinks = previous_->sinks();
    for (const auto& dir : dirs) {
      files_.push_back(dir.empty() ? nullptr
                                   : std::make_shared<spdlog::sinks::basic_file_sink_mt>(dir + "/log.txt", true));
      if (files_.back()) sinks.push_back(files_.back());
    }
    if (sinks.size() == previous_->sinks().size()) return;  // no folder: nothing to add
    // The console keeps the level the user chose; the files get debug and above.
    for (auto& s : previous_->sinks()) s->set_level(previous_->level());
    only(-1);
    auto logger = std::make_shared<spdlog::logger>("vantage", sinks.begin(), sinks.end());
    logger->set_level(spdlog::level::debug);
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  ~RunLog() { spdlog::set_default_logger(previous_); }
  /// From now on only run k's file takes the lines (its own modelling); -1: every run's again.
  void only(int k) {
    for (std::size_t i = 0; i < files_.size(); ++i)
      if (files_[i]) files_[i]->set_level(k < 0 || int(i) == k ? spdlog::level::debug : spdlog::level::off);
  }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::vector<std::shared_ptr<spdlog::sinks::basic_file_sink_mt>> files_;
};

// What a flight is made of: the resolved config without its modeler section.
YAML::Node withoutModeler(const MissionConfig& cfg) {
  YAML::Node n = YAML::Clone(cfg.resolved());
  n.remove("modeler");
  return n;
}
std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}
// The first top-level section outside modeler where `b` differs from `a`; "" where none does.
std::string flightDifference(const MissionConfig& a, const MissionConfig& b) {
  const YAML::Node na = withoutModeler(a), nb = withoutModeler(b);
  for (const auto& kv : nb)
    if (emit(kv.second) != emit(na[kv.first.as<std::string>()])) return kv.first.as<std::string>();
  for (const auto& kv : na)  // a section only `a` has
    if (!nb[kv.first.as<std::string>()]) return kv.first.as<std::string>();
  return "";
}

// A run that shares a flight writes the same map and clouds as the flight's first folder: hard
// links to those files (a copy where the folders lie on different file systems). Each file is
// written whole by rename, so replacing one later replaces the link, not the other run's file.
void linkFlightFiles(const std::string& from, const std::string& to, bool map, bool clouds) {
  const auto link = [](const fs::path& src, const fs::path& dst) {
    std::error_code ec;
    fs::create_hard_link(src, dst, ec);
    if (ec) writeFileAtomicallyVia(dst.string(), [&](const std::string& tmp) { fs::copy_file(src, tmp); });
  };
  if (map) link(fs::path(from) / "map_final.bt", fs::path(to) / "map_final.bt");
  if (clouds) {
    ensureDirectory(to + "/clouds");
    for (const auto& f : fs::directory_iterator(fs::path(from) / "clouds"))
      link(f.path(), fs::path(to) / "clouds" / f.path().filename());
  }
}

// Wall time per stage, in the order the stages first ran.
struct StageClock {
  std::vector<std::pair<std::string, double>>& out;
  void add(const char* name, double s) {
    for (auto& kv : out)
      if (kv.first == name) return void(kv.second += s);
    out.emplace_back(name, s);
  }
};

}  // namespace

MissionCheck::MissionCheck() = default;
MissionCheck::~MissionCheck() = default;

void MissionCheck::check(const MissionConfig& cfg, const PluginRegistry& registry) {
  using namespace mission;
  // Scenes are loaded once per distinct scene section (a sweep's runs mostly share one).
  const std::string key = cfg.source + "\n" + emit(cfg.resolved()["scene"]);
  auto it = scenes_.find(key);
  if (it == scenes_.end()) it = scenes_.emplace(key, buildScene(cfg)).first;
  World world = buildWorld(cfg, it->second, /*with_prior=*/false);
  PlanningContext ctx(*world.map, world.camera, world.target, world.workspace, world.uav, cfg.seed,
                      cfg.threads > 0 ? cfg.threads : hardwareThreads(), cfg.budget);
  if (!world.environment.triangles.empty()) ctx.setEnvironment(&world.environment);
  createRoles(cfg, registry, ctx, world.scene.get());
}

WorldGeometry worldGeometry(const MissionConfig& config) {
  const mission::World w = mission::buildWorld(config, mission::buildScene(config), false);
  return {w.scene, w.target.box(), w.workspace, w.uav, w.target, w.camera};
}

std::unique_ptr<WorldModel> startMap(const MissionConfig& config) {
  return mission::buildWorld(config, mission::buildScene(config)).map;
}

MissionSummary runMission(const MissionConfig& cfg, const PluginRegistry& registry, const RunOptions& opt) {
  return runMissions({cfg}, {opt.out_dir}, registry, opt).front();
}

std::vector<MissionSummary> runMissions(const std::vector<MissionConfig>& configs,
                                        const std::vector<std::string>& out_dirs, const PluginRegistry& registry,
                                        const RunOptions& opt) {
  using namespace mission;
  if (configs.empty() || out_dirs.size() != configs.size())
    throw std::invalid_argument("runMissions: one folder per config, at least one config");
  const MissionConfig& cfg = configs.front();
  const std::size_t n = configs.size();
  if (n > 1) {
    for (std::size_t k = 1; k < n; ++k)
      if (const std::string section = flightDifference(cfg, configs[k]); !section.empty())
        throw ConfigError("runs that share one flight may differ only in their modeler section; run " +
                          std::to_string(k + 1) + " (" + (out_dirs[k].empty() ? "no folder" : out_dirs[k]) +
                          ") differs in '" + section + "'");
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < k; ++j)
        if (!out_dirs[k].empty() && out_dirs[k] == out_dirs[j])
          throw ConfigError("two runs would write the same folder '" + out_dirs[k] + "'");
  }
  const auto t_start = Clock::now();
  MissionSummary sum;  // the flight's; each run's summary starts from it
  sum.seed = cfg.seed;
  sum.mission = cfg.name;
  for (int r = 0; r < kRoleCount; ++r) sum.plugins.emplace_back(toString(static_cast<Role>(r)), cfg.roles[r].type);
  for (std::size_t k = 0; k < n; ++k)
    if (!out_dirs[k].empty()) prepareRunDirectory(out_dirs[k], opt.overwrite);
  for (std::size_t k = 0; k < n; ++k)
    if (!out_dirs[k].empty()) writeResolvedConfig(out_dirs[k], configs[k]);
  RunLog run_log(out_dirs);
  StageClock stage{sum.stage_seconds};
  auto stopRequested = [&] { return opt.stop && opt.stop->load(); };
  std::vector<ViewRow> views;
  std::vector<Capture> captures;
  std::vector<std::optional<Pose>> truth;  // per capture, where the executor knew it
  std::vector<MissionSummary> sums(n);
  std::vector<char> recorded(n, 0);  // the run's outcome is in its summary (success or failure)
  std::exception_ptr first_error;
  // A failed run's summary is the flight's so far, with its own modeller and the reason.
  const auto recordFailure = [&](std::size_t k, const std::string& what) {
    MissionSummary& s = sums[k];
    s = sum;
    s.plugins[static_cast<int>(Role::Modeler)].second = configs[k].role(Role::Modeler).type;
    s.status = MissionStatus::Failed;
    s.reason = what;
    s.wall_time_s = seconds(t_start);
    recorded[k] = 1;
    if (out_dirs[k].empty()) return;
    try {
      writeIterations(out_dirs[k], s.iterations);
      writeSummary(out_dirs[k], s);
    } catch (const std::exception& e2) {
      spdlog::error("could not record the failure: {}", e2.what());
    }
  };
  try {
    auto t = Clock::now();
    World world = buildWorld(cfg, buildScene(cfg));
    WorldModel& map = *world.map;
    PlanningContext ctx(map, world.camera, world.target, world.workspace, world.uav, cfg.seed,
                        cfg.threads > 0 ? cfg.threads : hardwareThreads(), cfg.budget);
    ctx.setStopFlag(opt.stop);
    if (!world.environment.triangles.empty()) ctx.setEnvironment(&world.environment);
    Roles roles = createRoles(cfg, registry, ctx, world.scene.get());
    // The other runs' modellers, configured before flying like every role: one that cannot be
    // configured fails its own run only.
    std::vector<std::shared_ptr<Modeler>> modelers{roles.modeler};
    for (std::size_t k = 1; k < n; ++k) {
      try {
        modelers.push_back(createModeler(configs[k], registry, ctx));
      } catch (const Error& e) {
        spdlog::error("run {}: {}", k + 1, e.what());
        recordFailure(k, e.what());
        modelers.push_back(nullptr);
        if (!first_error) first_error = std::current_exception();
      }
    }
    sum.target_cells = map.countCells(world.target.box());
    stage.add("initialize", seconds(t));
    spdlog::info("mission '{}': scene {}, {} initial views, target box {} cells, {} threads{}", cfg.name,
                 world.scene ? world.scene->name : "none", ctx.initialViews().size(), sum.target_cells, ctx.threads(),
                 n > 1 ? fmt::format(", one flight modelled by {} modellers", n) : std::string());

    std::optional<GroundTruthEvaluation> gt;
    if (!world.scene)
      sum.no_ground_truth = "the config has no scene (scene.name: none)";
    else if (world.scene->targetMesh().triangles.empty())
      sum.no_ground_truth = "the scene has no target object";
    else {
      t = Clock::now();
      gt.emplace(*world.scene, world.target, map, ctx.threads());
      stage.add("evaluate", seconds(t));
      if (const auto hidden = gt->interiorCells())
        spdlog::debug("ground truth: {} target cells wholly inside the object, found in {:.2f} s", *hidden, seconds(t));
    }
    IterationRecord metrics;  // the ground-truth figures after the last flown step
    if (gt) metrics.lenient_coverage = 0.0, metrics.views_5mm = metrics.views_10mm = FScore{};

    sum.unknown_cells_initial = map.countUnknown(world.target.box());
    if (gt) sum.object_interior_cells = gt->interiorCells();
    auto progress = [&](const MissionSummary& s, const std::vector<Eigen::Vector3f>* model, bool done) {
      if (opt.on_progress) opt.on_progress(MissionProgress{s, views, captures, map, model, done});
    };
    progress(sum, nullptr, false);
    sum.termination = Termination::MaxViews;
    for (int i = 0; i < cfg.termination.max_views; ++i) {
      if (stopRequested()) {
        sum.termination = Termination::Interrupted;
        sum.reason = "interrupted before view " + std::to_string(i);
        break;
      }
      StepResult step = runStep(i, roles, ctx, map, cfg.termination, views, cfg.map.help_clouds);
      IterationRecord& row = step.record;
      // Unchanged unless this step flies.
      row.lenient_coverage = metrics.lenient_coverage;
      row.views_5mm = metrics.views_5mm;
      row.views_10mm = metrics.views_10mm;
      if (gt) {
        t = Clock::now();
        row.unknown_inside_object = gt->unknownInside(map);
        stage.add("evaluate", seconds(t));
      }
      stage.add("score", row.t_score_s);
      stage.add("optimize", row.t_optimize_s);
      if (row.plan_status) stage.add("plan", row.t_plan_s);
      ExecutionResult& ex = step.execution;
      if (!ex.captures.empty()) {
        stage.add("execute", row.t_execute_s);
        stage.add("map_update", row.t_map_s);
      }
      sum.views_evaluated += row.views_evaluated;
      sum.path_length_m += ex.path_length_m;
      sum.flight_time_s += ex.flight_time_s;
      for (std::size_t k = 0; k < ex.captures.size(); ++k) {
        ex.captures[k].kind == CaptureKind::Main ? ++sum.main_clouds : ++sum.help_clouds;
        truth.push_back(ex.true_poses.empty() ? std::nullopt : std::optional<Pose>(ex.true_poses[k]));
      }
      if (gt && !ex.captures.empty()) {
        t = Clock::now();
        gt->addCaptures(ex.captures, ex.true_poses, row);
        metrics = row;
        stage.add("evaluate", seconds(t));
      }
      // Moved, not copied: a step's clouds are megabytes and the step is done with them.
      captures.insert(captures.end(), std::make_move_iterator(ex.captures.begin()),
                      std::make_move_iterator(ex.captures.end()));
      sum.iterations.push_back(row);
      progress(sum, nullptr, false);
      if (step.stop != Termination::None) {
        sum.termination = step.stop;
        sum.reason = step.reason;
        break;
      }
    }
    sum.unknown_cells_final = map.countUnknown(world.target.box());
    // The map has not changed since the last step's count.
    if (gt)
      sum.unknown_inside_object_final =
          sum.iterations.empty() ? gt->unknownInside(map) : sum.iterations.back().unknown_inside_object;
    const bool interrupted = sum.termination == Termination::Interrupted || stopRequested();
    if (interrupted && sum.termination != Termination::Interrupted) {
      sum.termination = Termination::Interrupted;
      sum.reason = "interrupted after view " + std::to_string(sum.iterations.size() - 1);
    }
    const double flight_s = seconds(t_start);

    // --- per run: what was collected, then its model (skipped when interrupted) ------------------
    // Each run's stage times and wall time count the flight as its own (what a run alone takes).
    std::string written;  // the first folder that holds the flight's map and clouds
    for (std::size_t k = 0; k < n; ++k) {
      if (recorded[k]) continue;
      run_log.only(int(k));
      try {
        const auto t_run = Clock::now();
        const std::string& dir = out_dirs[k];
        MissionSummary& s = sums[k];
        s = sum;
        s.plugins[static_cast<int>(Role::Modeler)].second = configs[k].role(Role::Modeler).type;
        StageClock run_stage{s.stage_seconds};
        t = Clock::now();
        if (!dir.empty() && !written.empty()) {
          linkFlightFiles(written, dir, cfg.output.save_map, cfg.output.save_clouds);
        } else if (!dir.empty()) {
          if (cfg.output.save_map) map.saveBinary(dir + "/map_final.bt");
          if (cfg.output.save_clouds) writeCaptures(dir, captures, truth);
          written = dir;
        }
        run_stage.add("write", seconds(t));
        ModelResult model;
        if (!interrupted) {
          t = Clock::now();
          model = callPlugin(*modelers[k], Role::Modeler, "modelling the captures",
                             [&] { return modelers[k]->build(captures, dir); });
          run_stage.add("model", seconds(t));
          if (!model.mesh.triangles.empty()) {
            s.mesh_closed = isClosedSurface(model.mesh);
            s.mesh_triangles = model.mesh.triangles.size();
          }
          s.registrations = registrationRecords(model, captures, truth);
          meanPoseErrors(s);
        } else {
          model.status = ModelStatus::Failed;
          model.message = "not modelled: the mission was interrupted";
        }

        t = Clock::now();
        if (gt) {
          const bool built = model.status == ModelStatus::Success;
          gt->finalMetrics(built ? &model.points_world : nullptr,
                           built && !model.mesh.triangles.empty() ? &model.mesh : nullptr, s);
        }
        run_stage.add("evaluate", seconds(t));
        s.status = interrupted ? MissionStatus::Interrupted : MissionStatus::Success;
        if (s.reason.empty()) s.reason = "completed";
        s.wall_time_s = flight_s + seconds(t_run);
        if (!dir.empty()) {
          writeIterations(dir, s.iterations);
          if (cfg.output.save_views) writeViews(dir, views);
          writeSummary(dir, s);
        }
        recorded[k] = 1;
        if (k == 0) progress(s, model.status == ModelStatus::Success ? &model.points_world : nullptr, true);
        spdlog::info(
            "mission '{}' {}: unknown cells {} -> {}, F-score at 5 mm {}, {} main + {} help clouds, path {:.2f} m, "
            "flight {:.0f} s, wall {:.1f} s",
            cfg.name, toString(s.status), s.unknown_cells_initial, s.unknown_cells_final,
            s.views_5mm ? fmt::format("{:.1f}%", 100.0 * s.views_5mm->fscore) : std::string("n/a"), s.main_clouds,
            s.help_clouds, s.path_length_m, s.flight_time_s, s.wall_time_s);
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        recordFailure(k, e.what());
        if (!first_error) first_error = std::current_exception();
      }
    }
    run_log.only(-1);
  } catch (const std::exception& e) {
    // The flight failed: every run records it.
    run_log.only(-1);
    spdlog::error("{}", e.what());
    for (std::size_t k = 0; k < n; ++k)
      if (!recorded[k]) recordFailure(k, e.what());
    throw;
  }
  if (first_error) std::rethrow_exception(first_error);
  return sums;
}

}  // namespace vantage
