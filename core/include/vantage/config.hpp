#pragma once
// Mission configuration: YAML with one block per role plus the core sections, validated against
// declared schemas before anything runs. Each core section is read straight into its struct.
#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/context.hpp"
#include "vantage/parameters.hpp"
#include "vantage/plugin.hpp"
#include "vantage/target_volume.hpp"
#include "vantage/world_model.hpp"

namespace vantage {

class PluginRegistry;

/// `scene`: the simulated world (ground truth), or none for a mission whose executor brings its
/// own captures (a real UAV, a replay).
struct SceneConfig {
  std::string name = "thesis_validation";  ///< a built-in scene, "file", or "none"
  std::string object = "cereal";
  std::string object_mesh;
  bool object_mesh_y_up = false;
  std::string file;
  bool none() const { return name == "none"; }
  static void declareParameters(ParamBinder<SceneConfig>& p);
};

/// `target`: the object's rough pose and size, as an operator would give it.
struct TargetConfig {
  std::optional<Eigen::Vector3d> center;
  std::optional<double> radius_m, height_m;
  double scale = 1.5;
  TargetVolume::Shape shape = TargetVolume::Shape::Cube;
  static void declareParameters(ParamBinder<TargetConfig>& p);
};

struct CameraConfig {
  double hfov_deg = 54.0, vfov_deg = 45.0;
  int width = 640, height = 480;
  double near_m = 0.35, far_m = 3.0;
  int ray_step_px = 10;
  CameraModel model() const;
  static void declareParameters(ParamBinder<CameraConfig>& p);
};

struct UavConfig {
  double radius_m = 0.2;
  double max_speed_mps = 0.5;
  double max_yaw_rate_dps = 30.0;
  std::optional<Eigen::Vector3d> start_position;
  double start_yaw_deg = 0.0;
  static void declareParameters(ParamBinder<UavConfig>& p);
};

enum class MapPrior { None, Environment };
struct MapConfig {
  double resolution_m = 0.025;
  double prob_hit = 0.7, prob_miss = 0.4;
  double clamp_min = 0.1192, clamp_max = 0.971;
  double max_range_m = -1.0;
  MapPrior prior = MapPrior::None;
  bool help_clouds = false;  ///< insert the help clouds too (the thesis: the main cloud only)
  /// The octree's options; a negative max_range_m takes the camera's far range.
  MapOptions options(double camera_far_m) const;
  static void declareParameters(ParamBinder<MapConfig>& p);
};

/// `workspace`: where the UAV may fly; by default the scene's.
struct WorkspaceConfig {
  std::optional<Eigen::Vector3d> min, max;
  static void declareParameters(ParamBinder<WorkspaceConfig>& p);
};

struct OutputConfig {
  bool save_clouds = true, save_map = true, save_views = true;
  static void declareParameters(ParamBinder<OutputConfig>& p);
};

struct TerminationConfig {
  int max_views = 5;
  double min_gain = 0.0;
  long long min_unknown_change = 0;
  int plan_attempts = 5;
  static void declareParameters(ParamBinder<TerminationConfig>& p);
};

/// True for a name usable as one path component: letters, digits, '.', '-', '_', not "." or "..".
bool isFileSafeName(const std::string& name);

/// The top-level scalars.
struct TopLevelConfig {
  std::string name;
  long long seed = 1;
  int threads = 0;
  static void declareParameters(ParamBinder<TopLevelConfig>& p);
};

/// The core sections and their schemas.
struct CoreSections {
  static const std::vector<std::string>& names();  ///< scene, target, camera, uav, map, workspace, output, termination
  static const ParamSchema& schema(const std::string& section);
};

/// Default plugin per role when a config leaves the role out.
const char* defaultPluginType(Role role);

struct MissionConfig {
  std::string source;  ///< file the config came from ("" for a string)
  std::string name;    ///< mission name (defaults to the file's stem)
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0 = all cores
  SceneConfig scene;
  TargetConfig target;
  CameraConfig camera;
  UavConfig uav;
  MapConfig map;
  WorkspaceConfig workspace;
  OutputConfig output;
  TerminationConfig termination;
  Budget budget;
  std::array<PluginConfig, kRoleCount> roles;
  std::map<std::string, ParamSet> sections;      ///< the validated values of each core section
  std::map<std::string, std::string> locations;  ///< dotted key -> "file:line:col" (or "--set key") it came from

  /// Where `key` was given ("file:line:col", "--set key"), or the config file when it was not.
  std::string where(const std::string& key) const;

  const ParamSet& section(const std::string& name) const { return sections.at(name); }
  const PluginConfig& role(Role r) const { return roles[static_cast<int>(r)]; }
  /// The fully resolved config: every section and plugin parameter with its value.
  YAML::Node resolved() const;
};

/// One `--set a.b.c=value` override; the value is parsed as YAML.
struct Override {
  std::string key;
  std::string value;
};
Override parseOverride(const std::string& text);  ///< throws ConfigError on "no = sign"

/// Loads, applies overrides and validates. Throws ConfigError with file:line:column, the dotted
/// key, the value and the violated constraint.
MissionConfig loadConfig(const std::string& path, const PluginRegistry& registry,
                         const std::vector<Override>& overrides = {});
MissionConfig parseConfig(const std::string& yaml_text, const std::string& source_name, const PluginRegistry& registry,
                          const std::vector<Override>& overrides = {});

/// Validates one YAML mapping against a schema (types, ranges, choices, constraints); `path` is
/// the dotted prefix of its keys and `skip` lists keys handled elsewhere (e.g. "type").
/// `registry` is needed for Plugin-typed parameters (nested plugins).
/// `owner` names the mapping in an unknown-key message ("a scene file accepts: ..."); default:
/// the dotted path.
ParamSet validateParams(const ParamSchema& schema, const YAML::Node& node, const std::string& source,
                        const std::string& path, const std::vector<std::string>& skip = {},
                        const PluginRegistry* registry = nullptr, const std::string& owner = "");

}  // namespace vantage
