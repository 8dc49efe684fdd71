#pragma once
// What a plugin may use during a mission. Owned by the mission loop; outlives every plugin.
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"
#include "vantage/target_volume.hpp"

namespace vantage {

class WorldModel;
class Scorer;
class CollisionChecker;
class Executor;
class PluginRegistry;
namespace sim {
class Scene;
}

/// Physical limits of the UAV (config section `uav`).
struct UavModel {
  double radius_m = 0.25;              ///< bounding sphere of the airframe
  double max_speed_mps = 0.5;
  double max_yaw_rate_radps = 0.5;
  View start;                           ///< take-off view
};

struct MissionContext {
  WorldModel* map = nullptr;
  CameraModel camera;
  TargetVolume target;
  Box3d workspace;                      ///< where the UAV may fly (e.g. the cage), world frame
  UavModel uav;
  const sim::Scene* scene = nullptr;    ///< ground truth; only simulators and evaluation read it
  std::vector<View> initial_views;      ///< filled after the initializer ran
  // Other roles, for plugins that compose them (an optimizer uses the scorer and checker).
  Scorer* scorer = nullptr;
  CollisionChecker* collision = nullptr;
  Executor* executor = nullptr;
  std::uint64_t seed = 0;
  int threads = 1;                      ///< worker threads a plugin may use (>= 1)
  std::string run_dir;                  ///< output folder of the run ("" when none)
  const PluginRegistry* registry = nullptr;  ///< for plugins that build others (decorators)

  /// An independent, reproducible random stream for `stream` (e.g. the plugin's role name):
  /// the same seed and name give the same numbers, whatever other plugins draw.
  std::mt19937_64 rng(const std::string& stream) const;
};

}  // namespace vantage
