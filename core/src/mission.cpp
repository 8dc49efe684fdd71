#include "vantage/mission.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/version.hpp"
#include "vantage/world_model.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace vantage {

std::array<std::size_t, 5> scoreBuckets(const std::vector<double>& scores) {
  std::array<std::size_t, 5> b{};
  double mx = 0;
  for (double s : scores) mx = std::max(mx, s);
  for (double s : scores) {
    if (s <= 0.0) ++b[0];
    else if (s <= 0.5 * mx) ++b[1];
    else if (s <= 0.75 * mx) ++b[2];
    else if (s <= 0.9 * mx) ++b[3];
    else ++b[4];
  }
  return b;
}

namespace {

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

sim::Scene buildScene(const MissionConfig& cfg) {
  const ParamSet& s = cfg.section("scene");
  const std::string base = cfg.source.empty() ? "" : fs::path(cfg.source).parent_path().string();
  auto resolve = [&](const std::string& p) {
    if (p.empty() || fs::path(p).is_absolute() || base.empty()) return p;
    // Relative to the config file when it exists there, else to the working directory.
    const fs::path rel = fs::path(base) / p;
    return fs::exists(rel) ? rel.string() : p;
  };
  if (s.getString("name") == "file") return sim::loadSceneFile(resolve(s.getString("file")));
  return sim::makeBuiltinScene(s.getString("name"), s.getString("object"), resolve(s.getString("object_mesh")),
                               s.getString("object_mesh_up") == "y");
}

// The "given map" of thesis §1: every surface of the scene but the target, as occupied cells.
void insertEnvironmentPrior(WorldModel& map, const sim::Scene& scene, const Box3d& region) {
  const double res = map.resolution();
  for (const auto& o : scene.objects()) {
    if (o.is_target) continue;
    const std::size_t n = static_cast<std::size_t>(o.mesh.area() / (0.25 * res * res)) + 1;
    for (const auto& p : sampleSurface(o.mesh, std::min<std::size_t>(n, 4000000), 7)) {
      if (!region.contains(p.cast<double>())) continue;
      map.setCell(p.cast<double>(), map.options().clamp_max);
    }
  }
  map.finishEdits();
}

nlohmann::json viewJson(const View& v) {
  return {{"x", v.position_m.x()}, {"y", v.position_m.y()}, {"z", v.position_m.z()},
          {"yaw_deg", rad2deg(v.yaw_rad)}, {"tilt_deg", rad2deg(v.tilt_rad)}};
}

void writeSummary(const std::string& dir, const MissionConfig& cfg, const MissionSummary& s) {
  nlohmann::json j;
  j["status"] = s.status;
  j["reason"] = s.reason;
  j["termination"] = s.termination;
  j["mission"] = cfg.name;
  j["seed"] = s.seed;
  j["version"] = VANTAGE_VERSION_STRING;
  j["git"] = VANTAGE_GIT_DESCRIBE;
  j["plugins"] = nlohmann::json::object();
  for (int r = 0; r < kRoleCount; ++r) j["plugins"][toString(static_cast<Role>(r))] = cfg.roles[r].type;
  j["target_cells"] = s.target_cells;
  j["unknown_cells_initial"] = s.unknown_cells_initial;
  j["unknown_cells_final"] = s.unknown_cells_final;
  j["views_evaluated"] = s.views_evaluated;
  j["main_clouds"] = s.main_clouds;
  j["help_clouds"] = s.help_clouds;
  j["path_length_m"] = s.path_length_m;
  j["flight_time_s"] = s.flight_time_s;
  j["surface_coverage"] = s.surface_coverage;
  j["model"] = {{"accuracy_m", s.model_accuracy_m}, {"completeness_m", s.model_completeness_m},
                {"chamfer_m", s.model_chamfer_m}};
  nlohmann::json regs = nlohmann::json::array();
  for (const auto& r : s.registrations)
    regs.push_back({{"cloud", r.index}, {"kind", r.kind == CaptureKind::Main ? "main" : "help"},
                    {"prior_error_m", r.prior_error_m}, {"refined_error_m", r.refined_error_m},
                    {"prior_error_deg", rad2deg(r.prior_error_rad)}, {"refined_error_deg", rad2deg(r.refined_error_rad)},
                    {"converged", r.converged}});
  j["registration"] = regs;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [k, v] : s.stage_seconds) stages[k] = v;
  j["wall_time_s"] = stages;
  j["wall_time_s"]["total"] = s.wall_time_s;
  nlohmann::json its = nlohmann::json::array();
  for (const auto& it : s.iterations)
    its.push_back({{"iteration", it.iteration}, {"unknown_before", it.unknown_before}, {"unknown_after", it.unknown_after},
                   {"views_evaluated", it.views_evaluated}, {"max_score", it.max_score},
                   {"chosen", viewJson(it.chosen)}, {"plan_status", it.plan_status}, {"coverage", it.coverage},
                   {"path_length_m", it.path_length_m}, {"flight_time_s", it.flight_time_s},
                   {"help_clouds", it.help_clouds}, {"chosen_score", it.chosen_score}});
  j["iterations"] = its;
  writeFileAtomically(dir + "/summary.json", [&](std::ostream& o) { o << std::setw(2) << j << "\n"; });
}

void writeIterations(const std::string& dir, const std::vector<IterationRecord>& rows) {
  writeFileAtomically(dir + "/iterations.csv", [&](std::ostream& o) {
    o << "iteration,unknown_before,unknown_after,views_evaluated,cache_hits,A,B,C,D,E,max_score,chosen_score,"
         "x,y,z,yaw_deg,seed_index,plan_status,path_length_m,flight_time_s,help_clouds,"
         "coverage,t_score_s,t_optimize_s,t_plan_s,t_execute_s,t_map_s,optimizer_status\n";
    o << std::setprecision(9);
    for (const auto& r : rows) {
      o << r.iteration << ',' << r.unknown_before << ',' << r.unknown_after << ',' << r.views_evaluated << ','
        << r.cache_hits;
      for (auto b : r.buckets) o << ',' << b;
      o << ',' << r.max_score << ',' << r.chosen_score << ',' << r.chosen.position_m.x() << ',' << r.chosen.position_m.y()
        << ',' << r.chosen.position_m.z() << ',' << rad2deg(r.chosen.yaw_rad) << ',' << r.seed_index << ','
        << r.plan_status << ',' << r.path_length_m << ',' << r.flight_time_s << ',' << r.help_clouds << ','
        << r.coverage << ',' << r.t_score_s << ',' << r.t_optimize_s << ',' << r.t_plan_s << ',' << r.t_execute_s << ',' << r.t_map_s << ','
        << '"' << r.optimizer_message << '"' << '\n';
    }
  });
}

struct ViewRow {
  int iteration;
  EvaluatedView v;
};

void writeViews(const std::string& dir, const std::vector<ViewRow>& rows) {
  writeFileAtomically(dir + "/views.csv", [&](std::ostream& o) {
    o << "iteration,x,y,z,yaw,tilt,score,kind,seed_index\n" << std::setprecision(9);
    for (const auto& r : rows)
      o << r.iteration << ',' << r.v.view.position_m.x() << ',' << r.v.view.position_m.y() << ','
        << r.v.view.position_m.z() << ',' << r.v.view.yaw_rad << ',' << r.v.view.tilt_rad << ',' << r.v.score << ','
        << toString(r.v.kind) << ',' << r.v.seed_index << '\n';
  });
}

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

}  // namespace

MissionSummary runMission(const MissionConfig& cfg, const PluginRegistry& registry, const RunOptions& opt) {
  const auto t_start = Clock::now();
  MissionSummary sum;
  sum.seed = cfg.seed;
  const std::string& dir = opt.out_dir;
  if (!dir.empty()) {
    ensureDirectory(dir);
    writeFileAtomically(dir + "/config.resolved.yaml", [&](std::ostream& o) {
      YAML::Emitter e;
      e << cfg.resolved();
      o << "# resolved by vantage " << VANTAGE_VERSION_STRING << " (" << VANTAGE_GIT_DESCRIBE << ")\n" << e.c_str() << "\n";
    });
  }
  RunLog run_log(dir);
  std::vector<ViewRow> view_rows;
  std::vector<Capture> captures;
  auto stage = [&](const char* name, double s) {
    for (auto& kv : sum.stage_seconds)
      if (kv.first == name) return void(kv.second += s);
    sum.stage_seconds.emplace_back(name, s);
  };
  try {
    auto t = Clock::now();
    // --- the world ------------------------------------------------------------------------
    sim::Scene scene = buildScene(cfg);
    scene.build();
    const ParamSet& tgt = cfg.section("target");
    TargetObject object = scene.target;
    if (tgt.has("center")) object.center_m = tgt.getVector3("center");
    if (tgt.has("radius_m")) object.radius_m = tgt.getDouble("radius_m");
    if (tgt.has("height_m")) object.height_m = tgt.getDouble("height_m");

    const ParamSet& cam = cfg.section("camera");
    CameraModel camera = CameraModel::fromFov(cam.getDouble("hfov_deg"), cam.getDouble("vfov_deg"),
                                              int(cam.getInt("width")), int(cam.getInt("height")),
                                              cam.getDouble("near_m"), cam.getDouble("far_m"));
    camera.ray_step_px = int(cam.getInt("ray_step_px"));

    const ParamSet& m = cfg.section("map");
    MapOptions mo;
    mo.resolution_m = m.getDouble("resolution_m");
    mo.prob_hit = m.getDouble("prob_hit");
    mo.prob_miss = m.getDouble("prob_miss");
    mo.clamp_min = m.getDouble("clamp_min");
    mo.clamp_max = m.getDouble("clamp_max");
    mo.max_range_m = m.getDouble("max_range_m") < 0 ? camera.far_m : m.getDouble("max_range_m");
    WorldModel map(mo);

    MissionContext ctx;
    ctx.map = &map;
    ctx.camera = camera;
    ctx.target = TargetVolume(object, tgt.getDouble("scale"), TargetVolume::parseShape(tgt.getString("shape")));
    ctx.workspace = scene.workspace;
    ctx.scene = &scene;
    ctx.seed = cfg.seed;
    ctx.threads = cfg.threads > 0 ? cfg.threads : hardwareThreads();
    ctx.run_dir = dir;
    ctx.registry = &registry;
    const ParamSet& uav = cfg.section("uav");
    ctx.uav.radius_m = uav.getDouble("radius_m");
    ctx.uav.max_speed_mps = uav.getDouble("max_speed_mps");
    ctx.uav.max_yaw_rate_radps = deg2rad(uav.getDouble("max_yaw_rate_dps"));
    Eigen::Vector3d start = uav.has("start_position")
                                ? uav.getVector3("start_position")
                                : Eigen::Vector3d(scene.workspace.max().x() - 0.3, scene.workspace.max().y() - 0.3,
                                                  scene.workspace.min().z() + 0.2);
    ctx.uav.start = View(start, deg2rad(uav.getDouble("start_yaw_deg")), 0.0);
    if (m.getString("prior") == "environment") {
      Box3d region = scene.workspace;
      region.extend(ctx.target.box());
      insertEnvironmentPrior(map, scene, region);
    }
    sum.target_cells = map.countCells(ctx.target.box());

    // --- the roles, in dependency order ---------------------------------------------------
    auto make = [&](Role role) {
      auto p = registry.createPlugin(role, cfg.role(role).type);
      return p;
    };
    auto collision = std::dynamic_pointer_cast<CollisionChecker>(make(Role::CollisionChecker));
    auto scorer = std::dynamic_pointer_cast<Scorer>(make(Role::Scorer));
    auto executor = std::dynamic_pointer_cast<Executor>(make(Role::Executor));
    auto initializer = std::dynamic_pointer_cast<Initializer>(make(Role::Initializer));
    auto optimizer = std::dynamic_pointer_cast<Optimizer>(make(Role::Optimizer));
    auto planner = std::dynamic_pointer_cast<PathPlanner>(make(Role::PathPlanner));
    auto modeler = std::dynamic_pointer_cast<Modeler>(make(Role::Modeler));
    ctx.collision = collision.get();
    ctx.scorer = scorer.get();
    ctx.executor = executor.get();
    // Dependency order: decorators such as `robust` read the executor's error model.
    configurePlugin(*collision, Role::CollisionChecker, ctx, cfg.role(Role::CollisionChecker).params);
    configurePlugin(*executor, Role::Executor, ctx, cfg.role(Role::Executor).params);
    configurePlugin(*scorer, Role::Scorer, ctx, cfg.role(Role::Scorer).params);
    configurePlugin(*initializer, Role::Initializer, ctx, cfg.role(Role::Initializer).params);
    configurePlugin(*optimizer, Role::Optimizer, ctx, cfg.role(Role::Optimizer).params);
    configurePlugin(*planner, Role::PathPlanner, ctx, cfg.role(Role::PathPlanner).params);
    configurePlugin(*modeler, Role::Modeler, ctx, cfg.role(Role::Modeler).params);

    ctx.initial_views = initializer->initialViews();
    if (ctx.initial_views.empty())
      throw PluginError("initializer '" + cfg.role(Role::Initializer).type + "' returned no views");
    stage("initialize", seconds(t));
    spdlog::info("mission '{}': scene {}, {} initial views, target box {} cells, {} threads", cfg.name, scene.name,
                 ctx.initial_views.size(), sum.target_cells, ctx.threads);

    sum.unknown_cells_initial = map.countUnknown(ctx.target.box());
    // Ground truth for the coverage after each view: surface samples of the target, and the
    // captured points near it (true poses), accumulated as the mission flies.
    const sim::Mesh& truth = scene.targetMesh();
    const std::vector<Eigen::Vector3f> gt = truth.triangles.empty() ? std::vector<Eigen::Vector3f>{}
                                                                    : sampleSurface(truth, 20000, 12345);
    Box3d near_target = ctx.target.box();
    near_target.extend(near_target.min() - Eigen::Vector3d::Constant(2 * map.resolution()));
    near_target.extend(near_target.max() + Eigen::Vector3d::Constant(2 * map.resolution()));
    std::vector<Eigen::Vector3f> seen;
    double coverage_so_far = gt.empty() ? -1.0 : 0.0;
    const ParamSet& term = cfg.section("termination");
    const int max_views = int(term.getInt("max_views"));
    sum.termination = "max_views";
    for (int i = 0; i < max_views; ++i) {
      IterationRecord row;
      row.iteration = i;
      row.coverage = coverage_so_far;  // unchanged unless this step flies
      row.unknown_before = map.countUnknown(ctx.target.box());
      // Score the initial views; those the UAV cannot occupy are rejected.
      t = Clock::now();
      std::vector<double> scores(ctx.initial_views.size(), 0.0);
      scorer->scoreBatch(ctx.initial_views, scores);
      std::vector<double> step_scores;
      for (std::size_t k = 0; k < ctx.initial_views.size(); ++k) {
        const bool ok = collision->isFree(ctx.initial_views[k].position_m);
        if (!ok) scores[k] = 0.0;
        else step_scores.push_back(scores[k]);
        view_rows.push_back({i, {ctx.initial_views[k], scores[k], ok ? ViewKind::Initial : ViewKind::Rejected, int(k)}});
      }
      row.t_score_s = seconds(t);
      t = Clock::now();
      OptimizerResult res = optimizer->optimize(ctx.initial_views, scores);
      row.t_optimize_s = seconds(t);
      for (const auto& ev : res.evaluated) {
        view_rows.push_back({i, ev});
        if (ev.kind != ViewKind::Rejected) step_scores.push_back(ev.score);
      }
      row.views_evaluated = step_scores.size();
      row.cache_hits = res.cache_hits;
      row.buckets = scoreBuckets(step_scores);
      for (double s : step_scores) row.max_score = std::max(row.max_score, s);
      row.chosen = res.best;
      row.chosen_score = res.best_score;
      row.optimizer_message = res.message;
      row.seed_index = res.seed_index;
      sum.views_evaluated += row.views_evaluated;
      stage("score", row.t_score_s);
      stage("optimize", row.t_optimize_s);
      spdlog::info("view {}: {} unknown cells, {} views evaluated ({} cache hits), best score {:.1f} at ({:.2f}, {:.2f}, "
                   "{:.2f}) yaw {:.0f} deg",
                   i, row.unknown_before, row.views_evaluated, row.cache_hits, res.best_score, res.best.position_m.x(),
                   res.best.position_m.y(), res.best.position_m.z(), rad2deg(res.best.yaw_rad));
      if (res.status != OptimizerResult::Status::Success) {
        row.plan_status = "no_valid_view";
        row.unknown_after = row.unknown_before;
        sum.iterations.push_back(row);
        sum.termination = "no_valid_view";
        sum.reason = res.message;
        break;
      }
      // The first view is always flown: on an empty map gains built on observed surfaces (rear
      // side, proximity, area factor) are zero everywhere, and a first look is what they need.
      if (i > 0 && res.best_score <= term.getDouble("min_gain")) {
        row.plan_status = "not_flown";
        row.unknown_after = row.unknown_before;
        sum.iterations.push_back(row);
        sum.termination = "min_gain";
        sum.reason = "best score " + std::to_string(res.best_score) + " <= termination.min_gain";
        break;
      }
      // Plan to the best view; when no path reaches it, to the next candidates by score.
      t = Clock::now();
      PlanResult plan = planner->plan({executor->currentView(), res.best, res.seed_index});
      if (plan.status != PlanResult::Status::Success) {
        std::vector<EvaluatedView> candidates;
        for (std::size_t k = 0; k < ctx.initial_views.size(); ++k)
          if (scores[k] > 0 && collision->isFree(ctx.initial_views[k].position_m))
            candidates.push_back({ctx.initial_views[k], scores[k], ViewKind::Initial, int(k)});
        for (const auto& ev : res.evaluated)
          if (ev.kind != ViewKind::Rejected && ev.score > 0) candidates.push_back(ev);
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const EvaluatedView& a, const EvaluatedView& b) { return a.score > b.score; });
        const std::size_t attempts = std::size_t(term.getInt("plan_attempts"));
        for (std::size_t c = 0; c < candidates.size() && c + 1 < attempts; ++c) {
          if ((candidates[c].view.position_m - res.best.position_m).norm() < 1e-9) continue;
          spdlog::info("view {}: no path to the best view ({}); trying the candidate scoring {:.1f}", i, plan.message,
                       candidates[c].score);
          PlanResult alt = planner->plan({executor->currentView(), candidates[c].view, candidates[c].seed_index});
          if (alt.status == PlanResult::Status::Success) {
            plan = std::move(alt);
            row.chosen = candidates[c].view;
            row.chosen_score = candidates[c].score;
            row.seed_index = candidates[c].seed_index;
            break;
          }
        }
      }
      row.t_plan_s = seconds(t);
      stage("plan", row.t_plan_s);
      row.plan_status = toString(plan.status);
      if (plan.status != PlanResult::Status::Success) {
        row.unknown_after = row.unknown_before;
        sum.iterations.push_back(row);
        sum.termination = "plan_failed";
        sum.reason = "path planner: " + plan.message;
        spdlog::warn("view {}: no path ({}): {}", i, row.plan_status, plan.message);
        break;
      }
      t = Clock::now();
      ExecutionResult ex = executor->execute(plan.waypoints, i);
      row.t_execute_s = seconds(t);
      stage("execute", row.t_execute_s);
      row.path_length_m = ex.path_length_m;
      row.flight_time_s = ex.flight_time_s;
      sum.path_length_m += ex.path_length_m;
      sum.flight_time_s += ex.flight_time_s;
      t = Clock::now();
      for (const auto& c : ex.captures) {
        if (c.kind == CaptureKind::Help) {
          ++row.help_clouds;
          ++sum.help_clouds;
          continue;
        }
        // The map is updated with the main cloud at the pose the UAV believes, as a real UAV would.
        map.insertCloud(toWorld(c.points_camera, c.T_world_camera_estimated), c.T_world_camera_estimated.translation(),
                        ctx.threads);
        ++sum.main_clouds;
      }
      captures.insert(captures.end(), std::make_move_iterator(ex.captures.begin()),
                      std::make_move_iterator(ex.captures.end()));
      row.t_map_s = seconds(t);
      stage("map_update", row.t_map_s);
      row.unknown_after = map.countUnknown(ctx.target.box());
      if (!gt.empty()) {
        t = Clock::now();
        for (std::size_t k = captures.size() - ex.captures.size(); k < captures.size(); ++k)
          for (const auto& p : toWorld(captures[k].points_camera, captures[k].T_world_camera_true))
            if (near_target.contains(p.cast<double>())) seen.push_back(p);
        row.coverage = coverage_so_far = surfaceCoverage(gt, seen, map.resolution());
        stage("evaluate", seconds(t));
      }
      sum.iterations.push_back(row);
      if (ex.status != ExecutionResult::Status::Success) {
        sum.termination = "execution_aborted";
        sum.reason = ex.message;
        break;
      }
      const long change = long(row.unknown_before) - long(row.unknown_after);
      if (change < term.getInt("min_unknown_change")) {
        sum.termination = "min_unknown_change";
        sum.reason = "unknown cells changed by " + std::to_string(change);
        break;
      }
    }
    sum.unknown_cells_final = map.countUnknown(ctx.target.box());

    // --- outputs and the model -------------------------------------------------------------
    const ParamSet& out = cfg.section("output");
    t = Clock::now();
    if (!dir.empty()) {
      if (out.getBool("save_map")) map.saveBinary(dir + "/map_final.bt");
      if (out.getBool("save_clouds") && opt.save_clouds) {
        ensureDirectory(dir + "/clouds");
        writeFileAtomically(dir + "/clouds/poses.csv", [&](std::ostream& o) {
          o << "file,kind,iteration,est_x,est_y,est_z,true_x,true_y,true_z\n";
          int idx = 0;
          for (const auto& c : captures) {
            char name[64];
            std::snprintf(name, sizeof name, "%03d_%s.pcd", idx++, c.kind == CaptureKind::Main ? "main" : "help");
            writePcd(dir + "/clouds/" + name, c.points_camera, c.T_world_camera_estimated);
            const auto te = c.T_world_camera_estimated.translation(), tt = c.T_world_camera_true.translation();
            o << name << ',' << (c.kind == CaptureKind::Main ? "main" : "help") << ',' << c.iteration << ',' << te.x()
              << ',' << te.y() << ',' << te.z() << ',' << tt.x() << ',' << tt.y() << ',' << tt.z() << '\n';
          }
        });
      }
    }
    stage("write", seconds(t));
    t = Clock::now();
    ModelResult model = modeler->build(captures, dir);
    stage("model", seconds(t));
    sum.registrations = model.registrations;

    // --- evaluation against the ground truth ----------------------------------------------
    t = Clock::now();
    if (!truth.triangles.empty()) {
      sum.surface_coverage = coverage_so_far;
      if (model.status == ModelResult::Status::Success && !model.points_world.empty()) {
        // Accuracy against every true surface in the target box (the stand's top is real, too).
        sim::Mesh all;
        for (const auto& o : scene.objects()) all.append(o.mesh);
        std::vector<Eigen::Vector3f> surface;
        for (const auto& p : sampleSurface(all, 400000, 54321))
          if (near_target.contains(p.cast<double>())) surface.push_back(p);
        const SurfaceMetrics sm = compareToGroundTruth(gt, model.points_world, map.resolution());
        const SurfaceMetrics acc = compareToGroundTruth(surface, model.points_world, map.resolution());
        sum.model_accuracy_m = acc.accuracy_m;
        sum.model_completeness_m = sm.completeness_m;
        sum.model_chamfer_m = 0.5 * (sum.model_accuracy_m + sum.model_completeness_m);
      }
    }
    stage("evaluate", seconds(t));
    sum.status = "success";
    if (sum.reason.empty()) sum.reason = "completed";
    sum.wall_time_s = seconds(t_start);
    if (!dir.empty()) {
      writeIterations(dir, sum.iterations);
      if (out.getBool("save_views")) writeViews(dir, view_rows);
      writeSummary(dir, cfg, sum);
    }
    spdlog::info("mission '{}' done: unknown cells {} -> {}, coverage {:.1f}%, {} main + {} help clouds, "
                 "path {:.2f} m, flight {:.0f} s, wall {:.1f} s",
                 cfg.name, sum.unknown_cells_initial, sum.unknown_cells_final, 100.0 * sum.surface_coverage,
                 sum.main_clouds, sum.help_clouds, sum.path_length_m, sum.flight_time_s, sum.wall_time_s);
    return sum;
  } catch (const std::exception& e) {
    sum.status = "failed";
    sum.reason = e.what();
    sum.wall_time_s = seconds(t_start);
    spdlog::error("{}", e.what());
    if (!dir.empty()) {
      try {
        writeIterations(dir, sum.iterations);
        writeSummary(dir, cfg, sum);
      } catch (const std::exception& e2) {
        spdlog::error("could not record the failure: {}", e2.what());
      }
    }
    throw;
  }
}

}  // namespace vantage
