// The mission loop: the stages of stages.hpp in order, and the run's summary.
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <iterator>

#include "stages.hpp"
#include "vantage/errors.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"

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

// Every log line of the run also goes to its log.txt (debug and above); the console keeps the
// level the user chose.
class RunLog {
 public:
  explicit RunLog(const std::string& dir) : previous_(spdlog::default_logger()) {
    if (dir.empty()) return;
    auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(dir + "/log.txt", /*truncate=*/true);
    file->set_level(spdlog::level::debug);
    // The console keeps the level the user chose; the file gets debug and above.
    std::vector<spdlog::sink_ptr> sinks = previous_->sinks();
    for (auto& s : sinks) s->set_level(previous_->level());
    sinks.push_back(file);
    auto logger = std::make_shared<spdlog::logger>("vantage", sinks.begin(), sinks.end());
    logger->set_level(spdlog::level::debug);
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  ~RunLog() { spdlog::set_default_logger(previous_); }

 private:
  std::shared_ptr<spdlog::logger> previous_;
};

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
  YAML::Emitter e;
  e << cfg.resolved()["scene"];
  const std::string key = cfg.source + "\n" + e.c_str();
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
  using namespace mission;
  const auto t_start = Clock::now();
  MissionSummary sum;
  sum.seed = cfg.seed;
  sum.mission = cfg.name;
  for (int r = 0; r < kRoleCount; ++r) sum.plugins.emplace_back(toString(static_cast<Role>(r)), cfg.roles[r].type);
  const std::string& dir = opt.out_dir;
  if (!dir.empty()) {
    prepareRunDirectory(dir, opt.overwrite);
    writeResolvedConfig(dir, cfg);
  }
  RunLog run_log(dir);
  StageClock stage{sum.stage_seconds};
  auto stopRequested = [&] { return opt.stop && opt.stop->load(); };
  std::vector<ViewRow> views;
  std::vector<Capture> captures;
  std::vector<std::optional<Pose>> truth;  // per capture, where the executor knew it
  try {
    auto t = Clock::now();
    World world = buildWorld(cfg, buildScene(cfg));
    WorldModel& map = *world.map;
    PlanningContext ctx(map, world.camera, world.target, world.workspace, world.uav, cfg.seed,
                        cfg.threads > 0 ? cfg.threads : hardwareThreads(), cfg.budget);
    ctx.setStopFlag(opt.stop);
    if (!world.environment.triangles.empty()) ctx.setEnvironment(&world.environment);
    Roles roles = createRoles(cfg, registry, ctx, world.scene.get());
    sum.target_cells = map.countCells(world.target.box());
    stage.add("initialize", seconds(t));
    spdlog::info("mission '{}': scene {}, {} initial views, target box {} cells, {} threads", cfg.name,
                 world.scene ? world.scene->name : "none", ctx.initialViews().size(), sum.target_cells, ctx.threads());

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
    auto progress = [&](const std::vector<Eigen::Vector3f>* model, bool done) {
      if (opt.on_progress) opt.on_progress(MissionProgress{sum, views, captures, map, model, done});
    };
    progress(nullptr, false);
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
      progress(nullptr, false);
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

    // --- what was collected, then the model (skipped when interrupted) --------------------------
    t = Clock::now();
    if (!dir.empty()) {
      if (cfg.output.save_map) map.saveBinary(dir + "/map_final.bt");
      if (cfg.output.save_clouds) writeCaptures(dir, captures, truth);
    }
    stage.add("write", seconds(t));
    ModelResult model;
    if (!interrupted) {
      t = Clock::now();
      model = roles.modeler->build(captures, dir);
      stage.add("model", seconds(t));
      if (!model.mesh.triangles.empty()) {
        sum.mesh_closed = isClosedSurface(model.mesh);
        sum.mesh_triangles = model.mesh.triangles.size();
      }
      sum.registrations = registrationRecords(model, captures, truth);
      meanPoseErrors(sum);
    } else {
      model.status = ModelStatus::Failed;
      model.message = "not modelled: the mission was interrupted";
    }

    t = Clock::now();
    if (gt) {
      const bool built = model.status == ModelStatus::Success;
      gt->finalMetrics(built ? &model.points_world : nullptr,
                       built && !model.mesh.triangles.empty() ? &model.mesh : nullptr, sum);
    }
    stage.add("evaluate", seconds(t));
    sum.status = interrupted ? MissionStatus::Interrupted : MissionStatus::Success;
    if (sum.reason.empty()) sum.reason = "completed";
    sum.wall_time_s = seconds(t_start);
    if (!dir.empty()) {
      writeIterations(dir, sum.iterations);
      if (cfg.output.save_views) writeViews(dir, views);
      writeSummary(dir, sum);
    }
    progress(model.status == ModelStatus::Success ? &model.points_world : nullptr, true);
    spdlog::info(
        "mission '{}' {}: unknown cells {} -> {}, F-score at 5 mm {}, {} main + {} help clouds, path {:.2f} m, "
        "flight {:.0f} s, wall {:.1f} s",
        cfg.name, toString(sum.status), sum.unknown_cells_initial, sum.unknown_cells_final,
        sum.views_5mm ? fmt::format("{:.1f}%", 100.0 * sum.views_5mm->fscore) : std::string("n/a"), sum.main_clouds,
        sum.help_clouds, sum.path_length_m, sum.flight_time_s, sum.wall_time_s);
    return sum;
  } catch (const std::exception& e) {
    sum.status = MissionStatus::Failed;
    sum.reason = e.what();
    sum.wall_time_s = seconds(t_start);
    spdlog::error("{}", e.what());
    if (!dir.empty()) {
      try {
        writeIterations(dir, sum.iterations);
        writeSummary(dir, sum);
      } catch (const std::exception& e2) {
        spdlog::error("could not record the failure: {}", e2.what());
      }
    }
    throw;
  }
}

}  // namespace vantage
