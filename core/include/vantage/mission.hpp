#pragma once
// The mission loop, written once (thesis Algorithm 1): initialize -> score -> optimize -> plan ->
// execute -> update the map -> check termination -> model -> evaluate. Plugins only fill roles.
// Its stages are named functions in core/src/mission/ (docs/architecture.md walks through them).
#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/capture.hpp"
#include "vantage/config.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/geometry.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/status.hpp"
#include "vantage/target_volume.hpp"

namespace vantage {

class PluginRegistry;
namespace sim {
class Scene;
}

/// Table 5.1's buckets of one step's scores relative to its maximum:
/// A: score = 0, B: (0, 50%], C: (50, 75%], D: (75, 90%], E: > 90%.
std::array<std::size_t, 5> scoreBuckets(const std::vector<double>& scores);

/// One next-best-view step. Its fields are written by the output table (outputs.hpp).
struct IterationRecord {
  int iteration = 0;
  std::size_t unknown_before = 0;  ///< never-observed cells in the target volume
  std::size_t unknown_after = 0;
  std::size_t views_evaluated = 0;  ///< initial views + optimizer evaluations (rejected ones excluded)
  std::size_t cache_hits = 0;
  std::array<std::size_t, 5> buckets{};
  double max_score = 0.0;
  View chosen;
  double chosen_score = 0.0;
  int seed_index = -1;
  std::optional<PlanStatus> plan_status;  ///< unset when the step stopped before planning
  std::string step_outcome;               ///< flown, not_flown (min_gain), no_valid_view, plan_failed, ...
  std::string optimizer_message;          ///< e.g. NLopt's status
  double path_length_m = 0.0;
  double flight_time_s = 0.0;
  int help_clouds = 0;
  /// Ground truth only. Lenient: the target's surface share with a point of any cloud (help
  /// clouds too) within one voxel. Strict: the main clouds so far at their true poses, at 5 and
  /// 10 mm (evaluation.hpp, FScore).
  std::optional<double> lenient_coverage;
  std::optional<FScore> views_5mm, views_10mm;
  /// Ground truth, a closed target only: of unknown_after, the cells wholly inside the solid
  /// target (no surface within the cell), where a ray ends only through pose or depth error.
  std::optional<std::size_t> unknown_inside_object;
  double t_score_s = 0, t_optimize_s = 0, t_plan_s = 0, t_execute_s = 0, t_map_s = 0;
};

/// Registration of one cloud against the ground truth (errors only where true poses exist).
struct RegistrationRecord {
  int cloud = 0;
  CaptureKind kind = CaptureKind::Main;
  bool converged = false;
  std::optional<double> prior_error_m, refined_error_m, prior_error_deg, refined_error_deg;
  /// How far the cloud's points land from their true place under each pose (meanPointDisplacement).
  std::optional<double> prior_point_error_m, refined_point_error_m;
};

struct MissionSummary {
  MissionStatus status = MissionStatus::Failed;
  Termination termination = Termination::None;
  std::string reason;  ///< failure reason or why the loop stopped
  std::string mission;
  std::uint64_t seed = 0;
  std::size_t target_cells = 0;
  std::size_t unknown_cells_initial = 0;
  std::size_t unknown_cells_final = 0;
  std::size_t views_evaluated = 0;
  std::size_t main_clouds = 0;
  std::size_t help_clouds = 0;
  double path_length_m = 0.0;
  double flight_time_s = 0.0;
  /// Why there are no ground-truth metrics ("" when there are).
  std::string no_ground_truth;
  std::optional<double> lenient_coverage;  ///< as IterationRecord's, after the last view
  /// Target-volume cells wholly inside a closed target, and how many of them were never observed
  /// at the end.
  std::optional<std::size_t> object_interior_cells, unknown_inside_object_final;
  std::optional<FScore> views_5mm, views_10mm;  ///< the main clouds at their true poses
  std::optional<FScore> model_5mm, model_10mm;  ///< the modeller's registered, fused cloud
  /// Means over the clouds whose true pose is known: the executor's estimate, and the modeller's.
  std::optional<double> prior_error_m, refined_error_m, prior_error_deg, refined_error_deg;
  std::optional<double> prior_point_error_m, refined_point_error_m;
  std::optional<double> model_accuracy_m, model_completeness_m, model_chamfer_m;
  /// The modeller's surface mesh, where it built one: F-scores, accuracy and completeness of its
  /// area-uniform samples, whether it is closed (isClosedSurface), its triangles.
  std::optional<FScore> mesh_5mm, mesh_10mm;
  std::optional<double> mesh_accuracy_m, mesh_completeness_m;
  std::optional<bool> mesh_closed;
  std::optional<std::size_t> mesh_triangles;
  std::vector<std::pair<std::string, std::string>> plugins;  ///< role -> type
  std::vector<RegistrationRecord> registrations;
  std::vector<IterationRecord> iterations;
  std::vector<std::pair<std::string, double>> stage_seconds;
  double wall_time_s = 0.0;
};

/// One row of views.csv: a view the step evaluated.
struct ViewRow {
  int iteration;
  EvaluatedView v;
};

class WorldModel;

/// What a mission has done so far, handed to `RunOptions::on_progress` (the live viewer): once
/// before the first step (no iterations, the start map), after every step, and once at the end
/// (`done`, with the model). Valid only during the call.
struct MissionProgress {
  const MissionSummary& summary;  ///< iterations so far; the final figures once `done`
  const std::vector<ViewRow>& views;
  const std::vector<Capture>& captures;
  const WorldModel& map;                      ///< after the last step's captures
  const std::vector<Eigen::Vector3f>* model;  ///< the modeller's cloud, once done (nullptr before)
  bool done = false;
};

struct RunOptions {
  /// "" = write nothing. Must be new or empty: a folder holding a previous run is refused unless
  /// `overwrite`, which clears it first (never a mix of two runs' files).
  std::string out_dir;
  bool overwrite = false;
  /// Polled between stages: when it turns true the mission stops at the next safe point, writes
  /// what it collected and ends with status `interrupted`.
  const std::atomic<bool>* stop = nullptr;
  /// Called on the mission's thread (see MissionProgress); an exception from it fails the mission.
  std::function<void(const MissionProgress&)> on_progress;
};

/// What validating the YAML cannot check, without flying: loads the scene file and meshes, checks
/// the start and the target against the workspace and the budget, and creates and configures
/// every role (their own checks: files they read, work they would do). Throws the error the
/// mission would fail with. `vantage validate` and a sweep's pre-validation run it; a mission
/// runs the same checks as it starts. Keeps the scenes it loaded for the next check.
class MissionCheck {
 public:
  MissionCheck();
  ~MissionCheck();
  void check(const MissionConfig& config, const PluginRegistry& registry);

 private:
  std::map<std::string, std::shared_ptr<const sim::Scene>> scenes_;
};

/// The world a config describes, built as a mission builds it but without flying: the scene
/// (nullptr for `scene.name: none`), the target volume's box and the workspace. For readers of a
/// run (the viewer) that need its geometry.
struct WorldGeometry {
  std::shared_ptr<const sim::Scene> scene;
  Box3d target_box;
  Box3d workspace;
  UavModel uav;  ///< limits and take-off view
  TargetVolume target;
  CameraModel camera;
};
WorldGeometry worldGeometry(const MissionConfig& config);

/// The map a mission of `config` starts from: empty, with the environment prior (every scene
/// surface but the target's) inserted. For scoring views outside a mission (Python, labs).
std::unique_ptr<WorldModel> startMap(const MissionConfig& config);

/// Runs one mission. Algorithm outcomes are statuses in the summary; configuration or plugin
/// errors are recorded (status "failed", reason, summary.json) and then rethrown.
MissionSummary runMission(const MissionConfig& config, const PluginRegistry& registry, const RunOptions& options);

/// Runs whose configs differ only in their modeller (the `modeler` section) share one flight:
/// configs[0]'s flight is flown once, then each config's modeller models it, and out_dirs[k] gets
/// configs[k]'s whole run, as runMission would write it — the same numbers (a modeller ablation
/// pays for the flight once). Each run's stage times and wall time count the flight as its own.
/// `options.out_dir` is not read; `on_progress` follows configs[0]'s run. Throws ConfigError before
/// flying when two configs differ outside `modeler`. A run whose modeller throws (configs[1..]'s
/// also when configured; configs[0]'s is configured with the other roles) records its failure and
/// the others go on; the first such error is rethrown at the end.
std::vector<MissionSummary> runMissions(const std::vector<MissionConfig>& configs,
                                        const std::vector<std::string>& out_dirs, const PluginRegistry& registry,
                                        const RunOptions& options);

}  // namespace vantage
