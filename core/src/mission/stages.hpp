#pragma once
// The stages of runMission (mission.cpp), each a function a reader can hold in their head. Not a
// public interface: docs/architecture.md points here.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/mission.hpp"
#include "vantage/plugin_factory.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/world_model.hpp"

namespace vantage::mission {

/// Stage 1 (world.cpp): what the mission plans in. The scene is the ground truth and exists only
/// when the config has one; everything else comes from the config, the scene filling gaps.
struct World {
  std::shared_ptr<const sim::Scene> scene;
  CameraModel camera;
  TargetVolume target;
  Box3d workspace;
  UavModel uav;
  std::unique_ptr<WorldModel> map;  ///< with its prior (the environment) inserted
  sim::Mesh environment;            ///< the known surfaces (map.prior: environment), else empty
};
/// The scene of the config (nullptr for scene.name: none): loads scene files and meshes.
std::shared_ptr<const sim::Scene> buildScene(const MissionConfig& config);
/// Throws ConfigError for a start or target outside the workspace and a target volume beyond
/// budget.max_target_cells, before allocating anything. `with_prior`: insert the environment.
World buildWorld(const MissionConfig& config, std::shared_ptr<const sim::Scene> scene, bool with_prior = true);

/// Stage 2 (roles.cpp): every role, created and configured in dependency order
/// (configureOrder()). Members are declared in that order, so dependents are destroyed first.
struct Roles {
  std::shared_ptr<CollisionChecker> collision;
  std::shared_ptr<Executor> executor;
  std::shared_ptr<Scorer> scorer;
  std::shared_ptr<Initializer> initializer;
  std::shared_ptr<Optimizer> optimizer;
  std::shared_ptr<PathPlanner> planner;
  std::shared_ptr<Modeler> modeler;
};
Roles createRoles(const MissionConfig& config, const PluginRegistry& registry, PlanningContext& context,
                  const sim::Scene* ground_truth);
/// The config's modeller alone (createRoles makes it too): for the variants that model one flight.
std::shared_ptr<Modeler> createModeler(const MissionConfig& config, const PluginRegistry& registry,
                                       PlanningContext& context);

/// A view evaluated in a step (a row of views.csv).
/// What one step did.
struct StepResult {
  IterationRecord record;
  ExecutionResult execution;             ///< empty when the step did not fly
  Termination stop = Termination::None;  ///< None: go on
  std::string reason;
};

/// Stage 3 (step.cpp): one next-best-view step: score the initial views, optimize, plan (with
/// fallback), fly, and insert the main cloud (and the help clouds when `help_clouds`) into the map
/// at the estimated pose.
StepResult runStep(int iteration, Roles& roles, PlanningContext& context, WorldModel& map,
                   const TerminationConfig& termination, std::vector<ViewRow>& views, bool help_clouds);

/// Stage 3b (step.cpp): a path to the best view; when none reaches it, to the next candidates in
/// score order (termination.plan_attempts in all). Updates the record's chosen view.
PlanResult planWithFallback(Roles& roles, const PlanningContext& context, const OptimizerResult& best,
                            const std::vector<double>& initial_scores, int attempts, IterationRecord& record);

/// Stage 4 (evaluate.cpp): metrics against the ground truth. Coverage accumulates as clouds come.
class GroundTruthEvaluation {
 public:
  /// `map` only lends its cell grid: the target volume's cells wholly inside the solid target are
  /// found once here.
  GroundTruthEvaluation(const sim::Scene& scene, const TargetVolume& target, const WorldModel& map, int threads);
  // The accumulators point at samples_: a copy would point at the original's.
  GroundTruthEvaluation(const GroundTruthEvaluation&) = delete;
  GroundTruthEvaluation& operator=(const GroundTruthEvaluation&) = delete;
  /// Adds captured clouds at their true poses — at their estimated ones where the executor knows
  /// no truth (`true_poses` empty: a real UAV, ros-sim) — and writes the coverage and F-scores so
  /// far into `row`.
  void addCaptures(const std::vector<Capture>& captures, const std::vector<Pose>& true_poses, IterationRecord& row);
  /// Of the target volume's cells, those wholly inside the solid target, which no surface point
  /// falls in (none known when its mesh is not closed), and how many of them `map` has never
  /// observed.
  std::optional<std::size_t> interiorCells() const;
  std::optional<std::size_t> unknownInside(const WorldModel& map) const;
  /// The metrics after the last view, and the model's: accuracy, completeness, Chamfer distance
  /// and F-scores, into `summary`.
  /// `mesh`: the modeller's surface, measured the same way from area-uniform samples of it.
  void finalMetrics(const std::vector<Eigen::Vector3f>* model, const sim::Mesh* mesh, MissionSummary& summary) const;

 private:
  std::vector<Eigen::Vector3f> nearTarget(const std::vector<Eigen::Vector3f>& points) const;
  double shareOfSamples(std::size_t n) const { return samples_.empty() ? 0.0 : double(n) / double(samples_.size()); }

  const sim::Scene& scene_;
  Box3d near_target_;
  double resolution_m_;
  int threads_;
  std::vector<Eigen::Vector3f> samples_;
  std::vector<char> covered_;  // per sample: a point of any cloud came within one voxel
  FScoreAccumulator views_;    // at 5 and 10 mm
  bool closed_target_ = false;
  std::vector<Eigen::Vector3f> interior_;  // centres of the target-volume cells wholly inside the target
};
/// Per cloud: the modeller's outcome and, where the true pose is known, the translation and
/// rotation errors of the prior and of the refined pose.
std::vector<RegistrationRecord> registrationRecords(const ModelResult& model, const std::vector<Capture>& captures,
                                                    const std::vector<std::optional<Pose>>& true_poses);
/// The means of the summary's registration records that have errors (prior and refined, m and deg).
void meanPoseErrors(MissionSummary& summary);

/// Stage 5 (outputs.cpp): the run folder's files, each written atomically.
void writeResolvedConfig(const std::string& dir, const MissionConfig& config);
void writeCaptures(const std::string& dir, const std::vector<Capture>& captures,
                   const std::vector<std::optional<Pose>>& true_poses);
void writeViews(const std::string& dir, const std::vector<ViewRow>& rows);
void writeIterations(const std::string& dir, const std::vector<IterationRecord>& rows);
void writeSummary(const std::string& dir, const MissionSummary& summary);

}  // namespace vantage::mission
