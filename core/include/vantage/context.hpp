#pragma once
// What every plugin may read during a mission: the planning context (as OMPL's SpaceInformation,
// apart from the query). Plugins get it as a const reference in configure(); the mission loop
// owns it and updates the live parts (initial views, the UAV's estimated view) between stages.
// It holds no ground truth: only the simulated executor and the evaluation see the scene.
#include <atomic>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"
#include "vantage/parameters.hpp"
#include "vantage/target_volume.hpp"

namespace vantage {

class WorldModel;
class Plugin;
namespace sim {
struct Mesh;
}

/// Physical limits of the UAV (config section `uav`).
struct UavModel {
  double radius_m = 0.2;  ///< bounding sphere of the airframe
  double max_speed_mps = 0.5;
  double max_yaw_rate_radps = 0.5;
  View start;  ///< take-off view
};

/// What a mission may take (config section `budget`): work and memory are estimated before
/// anything is allocated, and a mission beyond them is refused with the size it would have and the
/// keys to change (checkBudget).
struct Budget {
  double memory_mb = 8192;
  double max_target_cells = 5e7;
  double max_views_per_step = 5e6;
  static void declareParameters(ParamBinder<Budget>& p);
};

/// Throws ConfigError when `needed` exceeds `limit`: "<what> would need <needed> <unit>, more than
/// budget.<limit_key> = <limit>; <advice>".
void checkBudget(double needed, double limit, const std::string& what, const std::string& unit,
                 const std::string& limit_key, const std::string& advice);

/// How far the UAV's true pose may be from where it believes it is (Gaussian, per axis).
struct PoseErrorModel {
  double position_sigma_m = 0.0;
  double yaw_sigma_rad = 0.0;
};
/// The positioning presets executors offer: "gps" (3 cm, 1 deg), "mocap" (1 mm, 0.1 deg, the
/// thesis' OptiTrack), "none", or "custom" (the two sigmas given). Throws on another name.
PoseErrorModel positioningPreset(const std::string& name, double custom_position_sigma_m = 0.0,
                                 double custom_yaw_sigma_deg = 0.0);

/// Three draws of `dist` as a vector, in a defined order: z, then y, then x. A call such as
/// Vector3d(d(rng), d(rng), d(rng)) leaves the order to the compiler (GCC and clang differ), and
/// the numbers with it. z-y-x is what GCC builds of earlier versions did, so their results stand.
template <class Distribution, class Generator>
Eigen::Vector3d drawVector(Distribution& dist, Generator& rng) {
  const double z = dist(rng);
  const double y = dist(rng);
  const double x = dist(rng);
  return {x, y, z};
}

class PlanningContext {
 public:
  /// `map` must outlive the context (the mission's map, updated as it flies).
  PlanningContext(const WorldModel& map, const CameraModel& camera, const TargetVolume& target, const Box3d& workspace,
                  const UavModel& uav, std::uint64_t seed, int threads, const Budget& budget = {});

  /// The occupancy map. Changes between stages (after each main cloud), never during a call.
  const WorldModel& map() const { return *map_; }
  const CameraModel& camera() const { return camera_; }
  const TargetVolume& target() const { return target_; }
  /// Where the UAV may fly, world frame.
  const Box3d& workspace() const { return workspace_; }
  const UavModel& uav() const { return uav_; }
  std::uint64_t seed() const { return seed_; }
  /// Worker threads a plugin may use (>= 1).
  int threads() const { return threads_; }
  /// The mission's budget: plugins check what they will allocate against it in configure().
  const Budget& budget() const { return budget_; }

  /// The initial views once the initializer ran (empty before): path planners use them as safe
  /// waypoints.
  const std::vector<View>& initialViews() const { return initial_views_; }
  /// Where the UAV believes it is (the executor's estimate; the start view before it flies).
  const View& uavView() const { return uav_view_; }
  /// The arrival error the executor expects (zero when it does not know); set before scorers
  /// are configured, so a scorer may read it in configure().
  const PoseErrorModel& poseErrorModel() const { return pose_error_; }
  /// The known environment (config `map.prior: environment`): every surface of the scene but the
  /// target's, world frame, triangles wound outward — the "pre-existing map of the environment"
  /// the thesis assumes (§1), the surfaces the map's prior cells come from. nullptr without it.
  const sim::Mesh* environment() const { return environment_; }
  /// True once the user asked the mission to stop (SIGINT/SIGTERM). Long calls poll it (an
  /// executor flying a path holds the UAV and returns `interrupted`).
  bool stopRequested() const { return stop_ && stop_->load(); }

  /// An independent, reproducible random stream for plugin instance `owner` (keyed by its
  /// instance name and `stream`): the same seed and names give the same numbers whatever other
  /// plugins draw, and two instances of one plugin type draw different ones.
  std::mt19937_64 rng(const Plugin& owner, const std::string& stream = "") const;
  /// The 64-bit seed behind rng(owner, stream), for libraries with their own generators.
  std::uint64_t seedFor(const Plugin& owner, const std::string& stream = "") const;
  /// The same for a stream named outside any plugin (the mission's own draws, tests).
  std::uint64_t seedFor(const std::string& key) const;

  // --- the mission loop's side ----------------------------------------------------------------
  void setInitialViews(std::vector<View> views) { initial_views_ = std::move(views); }
  void setUavView(const View& v) { uav_view_ = v; }
  void setPoseErrorModel(const PoseErrorModel& m) { pose_error_ = m; }
  void setThreads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  void setStopFlag(const std::atomic<bool>* stop) { stop_ = stop; }
  /// `mesh` must outlive the context.
  void setEnvironment(const sim::Mesh* mesh) { environment_ = mesh; }

 private:
  const WorldModel* map_;
  CameraModel camera_;
  TargetVolume target_;
  Box3d workspace_;
  UavModel uav_;
  std::uint64_t seed_;
  int threads_;
  Budget budget_;
  std::vector<View> initial_views_;
  View uav_view_;
  PoseErrorModel pose_error_;
  const std::atomic<bool>* stop_ = nullptr;
  const sim::Mesh* environment_ = nullptr;
};

}  // namespace vantage
