#include "vantage/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/version.hpp"
#include "vantage/yaml_file.hpp"

namespace vantage {

namespace {

struct Source {
  std::string file;
  std::set<std::string> overridden;                         // dotted keys set by --set
  const PluginRegistry* registry = nullptr;                 // for Plugin-typed parameters
  std::map<std::string, std::string>* locations = nullptr;  // dotted key -> where it was given

  std::string where(const YAML::Node& node, const std::string& key) const {
    if (overridden.count(key)) return "--set " + key;
    const YAML::Mark m = node.Mark();
    if (m.is_null()) return file;
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
};

[[noreturn]] void fail(const Source& src, const YAML::Node& node, const std::string& key, const std::string& what) {
  throw ConfigError(src.where(node, key) + ": " + what);
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;  // only close typos
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(key, c);
    if (d < best_d) best_d = d, best = c;
  }
  // A key without its unit suffix ("hfov" for "hfov_deg").
  if (best.empty() && key.size() >= 3)
    for (const auto& c : candidates)
      if (c.rfind(key + "_", 0) == 0) return "; did you mean '" + c + "'?";
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

std::string scalarText(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "null";
}

const char* expectedText(ParamType t) {
  switch (t) {
    case ParamType::Bool:
      return "a bool (true/false)";
    case ParamType::Int:
      return "an integer";
    case ParamType::Double:
      return "a number";
    case ParamType::String:
      return "a string";
    case ParamType::Vector3:
      return "a list of 3 numbers [x, y, z]";
    case ParamType::Plugin:
      return "a plugin: a name or {type: NAME, ...parameters}";
  }
  return "?";
}

ParamSet validate(const ParamSchema& schema, const YAML::Node& node, const Source& src, const std::string& path,
                  const std::vector<std::string>& skip, const std::string& owner);

// A nested plugin: `NAME` or {type: NAME, ...}, validated against that plugin's schema.
PluginConfigPtr nestedPlugin(const ParamSpec& spec, const YAML::Node& v, const Source& src, const std::string& key) {
  const Role role = *spec.plugin_role;
  if (!src.registry) fail(src, v, key, key + ": plugin parameters need the plugin registry");
  std::string type = spec.plugin_default;
  YAML::Node params;
  if (v && v.IsScalar()) {
    type = v.Scalar();
  } else if (v && v.IsMap()) {
    if (v["type"]) {
      if (!v["type"].IsScalar()) fail(src, v["type"], key + ".type", key + ".type: expected a plugin name");
      type = v["type"].Scalar();
    }
    params = v;
  } else if (v && !v.IsNull()) {
    fail(src, v, key, key + " = " + scalarText(v) + ": expected " + expectedText(ParamType::Plugin));
  }
  const PluginInfo* info = src.registry->tryFind(role, type);
  if (!info) {
    std::string avail;
    std::vector<std::string> names;
    for (const auto* p : src.registry->plugins(role)) {
      avail += (avail.empty() ? "" : ", ") + p->name;
      names.push_back(p->name);
    }
    fail(src, v ? v : YAML::Node(), key + ".type",
         "unknown " + std::string(toString(role)) + " '" + type + "'" + suggestion(type, names) +
             "; available: " + avail);
  }
  auto np = std::make_shared<PluginConfig>();
  np->type = type;
  np->info = info;
  np->params = validate(info->schema, params, src, key, {"type"}, type + " " + toString(role));
  return np;
}

ParamValue convert(const ParamSpec& spec, const YAML::Node& v, const Source& src, const std::string& key) {
  if (spec.type == ParamType::Plugin) return nestedPlugin(spec, v, src, key);
  const bool shape_ok = spec.type == ParamType::Vector3 ? (v.IsSequence() && v.size() == 3) : v.IsScalar();
  try {
    if (shape_ok) {
      switch (spec.type) {
        case ParamType::Bool:
          return v.as<bool>();
        case ParamType::Int:
          return v.as<long long>();
        case ParamType::Double:
          return v.as<double>();
        case ParamType::String:
          return v.Scalar();
        case ParamType::Vector3:
          return Eigen::Vector3d(v[0].as<double>(), v[1].as<double>(), v[2].as<double>());
        case ParamType::Plugin:
          break;
      }
    }
  } catch (const YAML::BadConversion&) {
  }
  fail(src, v, key, key + " = " + scalarText(v) + ": expected " + expectedText(spec.type));
}

// Cross-field constraints of the schema, reported at the first related key the config sets,
// with every related value.
void checkConstraints(const ParamSchema& schema, const ParamSet& set, const YAML::Node& node, const Source& src,
                      const std::string& path) {
  const ParamConstraint* c = schema.firstViolated(set);
  if (!c) return;
  auto dotted = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  std::string values;
  YAML::Node at = node;
  std::string at_key = path;
  bool located = false;
  for (const auto& k : c->keys) {
    values += (values.empty() ? "" : ", ") + dotted(k) + " = " + (set.has(k) ? formatValue(set.at(k)) : "(unset)");
    if (located) continue;
    if (src.overridden.count(dotted(k))) {
      at_key = dotted(k), located = true;
    } else if (node && node.IsMap() && node[k]) {
      at = node[k], at_key = dotted(k), located = true;
    }
  }
  fail(src, at ? at : YAML::Node(), at_key, values + ". Violated constraint: " + c->description);
}

ParamSet validate(const ParamSchema& schema, const YAML::Node& node, const Source& src, const std::string& path,
                  const std::vector<std::string>& skip, const std::string& owner) {
  ParamSet set(schema);
  auto dotted = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  if (node && !node.IsNull()) {
    if (!node.IsMap()) fail(src, node, path, path + " = " + scalarText(node) + ": expected a mapping of parameters");
    std::vector<std::string> names;
    for (const auto& s : schema.specs()) names.push_back(s.name);
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      const std::string key = dotted(k);
      if (std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
      const ParamSpec* spec = schema.find(k);
      if (!spec) {
        std::string accepted = schema.names();
        for (const auto& s : skip) accepted += ", " + s;
        names.insert(names.end(), skip.begin(), skip.end());
        fail(src, kv.first, key,
             "unknown key '" + key + "'" + suggestion(k, names) + " (" + owner + " accepts: " + accepted + ")");
      }
      ParamValue value = convert(*spec, kv.second, src, key);
      const std::string violated = spec->check(value);
      if (!violated.empty())
        fail(src, kv.second, key, key + " = " + formatValue(value) + ". Violated constraint: " + violated);
      set.set(k, std::move(value));
      if (src.locations) (*src.locations)[key] = src.where(kv.second, key);
    }
  }
  // Plugin-typed parameters left out take their default plugin with its defaults.
  if (src.registry)
    for (const auto& spec : schema.specs())
      if (spec.type == ParamType::Plugin && !set.has(spec.name))
        set.set(spec.name, nestedPlugin(spec, YAML::Node(), src, dotted(spec.name)));
  checkConstraints(schema, set, node, src, path);
  return set;
}

const std::vector<std::string> kSectionNames = {"scene",     "target", "camera",      "uav",   "map",
                                                "workspace", "output", "termination", "budget"};
const std::vector<std::string> kScalarKeys = {"name", "seed", "threads"};

}  // namespace

const std::vector<std::string>& CoreSections::names() { return kSectionNames; }

const ParamSchema& CoreSections::schema(const std::string& section) {
  static const std::map<std::string, ParamSchema> schemas = {
      {"scene", schemaOf<SceneConfig>()},   {"target", schemaOf<TargetConfig>()},
      {"camera", schemaOf<CameraConfig>()}, {"uav", schemaOf<UavConfig>()},
      {"map", schemaOf<MapConfig>()},       {"workspace", schemaOf<WorkspaceConfig>()},
      {"output", schemaOf<OutputConfig>()}, {"termination", schemaOf<TerminationConfig>()},
      {"budget", schemaOf<Budget>()}};
  return schemas.at(section);
}

void SceneConfig::declareParameters(ParamBinder<SceneConfig>& p) {
  std::vector<std::string> scenes = sim::builtinScenes();
  scenes.push_back("file");
  scenes.push_back("none");
  p.add("name", &SceneConfig::name,
        "built-in scene, 'file' to load `file`, or 'none' (no simulated world: the executor brings the captures)")
      .oneOf(scenes);
  p.add("object", &SceneConfig::object, "object of the cage scene (Table 5.4)").oneOf(sim::cageObjects());
  p.add("object_mesh", &SceneConfig::object_mesh,
        "mesh file (PLY/OBJ/OFF/STL) replacing the procedural target, scaled to its size");
  p.choice("object_mesh_up", &SceneConfig::object_mesh_y_up, {{"z", false}, {"y", true}},
           "the mesh file's up axis (the Stanford bunny and dragon are y-up)");
  p.add("file", &SceneConfig::file, "scene file (YAML) when name is 'file'; relative to the config's folder");
  p.require(
      "name = file needs a file", [](const SceneConfig& s) { return s.name != "file" || !s.file.empty(); },
      &SceneConfig::name, &SceneConfig::file);
}

void TargetConfig::declareParameters(ParamBinder<TargetConfig>& p) {
  p.add("center", &TargetConfig::center, "centre of the object's bounding cylinder; default: the scene's target")
      .withUnit("m");
  p.add("radius_m", &TargetConfig::radius_m, "rough radius of the object; default: the scene's target")
      .range(0.001, 10)
      .withUnit("m");
  p.add("height_m", &TargetConfig::height_m, "rough height of the object; default: the scene's target")
      .range(0.001, 10)
      .withUnit("m");
  p.add("scale", &TargetConfig::scale, "target volume = scale x the object's rough size (thesis: 1.5)")
      .range(1.0, 10.0);
  p.choice("shape", &TargetConfig::shape,
           {{"cube", TargetVolume::Shape::Cube}, {"per_axis", TargetVolume::Shape::PerAxis}},
           "cube: edge scale*max(2r, h); per_axis: scale*(2r, 2r, h)");
}

void CameraConfig::declareParameters(ParamBinder<CameraConfig>& p) {
  p.add("hfov_deg", &CameraConfig::hfov_deg, "horizontal field of view (Primesense: 54)").range(1, 179).withUnit("deg");
  p.add("vfov_deg", &CameraConfig::vfov_deg, "vertical field of view (Primesense: 45)").range(1, 179).withUnit("deg");
  p.add("width", &CameraConfig::width, "image width").range(1, 10000).withUnit("px");
  p.add("height", &CameraConfig::height, "image height").range(1, 10000).withUnit("px");
  p.add("near_m", &CameraConfig::near_m, "no depth return closer than this").range(0.01, 100).withUnit("m");
  p.add("far_m", &CameraConfig::far_m, "no depth return beyond this; scorer rays stop here")
      .range(0.02, 100)
      .withUnit("m");
  p.add("ray_step_px", &CameraConfig::ray_step_px, "scorers cast one ray per ray_step_px x ray_step_px pixels")
      .range(1, 1000)
      .withUnit("px");
  p.require(
      "far_m > near_m", [](const CameraConfig& c) { return c.far_m > c.near_m; }, &CameraConfig::far_m,
      &CameraConfig::near_m);
  p.require(
      "ray_step_px <= min(width, height)",
      [](const CameraConfig& c) { return c.ray_step_px <= std::min(c.width, c.height); }, &CameraConfig::ray_step_px,
      &CameraConfig::width, &CameraConfig::height);
}

CameraModel CameraConfig::model() const {
  CameraModel c = CameraModel::fromFov(hfov_deg, vfov_deg, width, height, near_m, far_m);
  c.ray_step_px = ray_step_px;
  return c;
}

void UavConfig::declareParameters(ParamBinder<UavConfig>& p) {
  p.add("radius_m", &UavConfig::radius_m, "bounding-sphere radius of the airframe").range(0.0, 5).withUnit("m");
  p.add("max_speed_mps", &UavConfig::max_speed_mps, "cruise speed").range(0.01, 50).withUnit("m/s");
  p.add("max_yaw_rate_dps", &UavConfig::max_yaw_rate_dps, "yaw rate").range(0.1, 720).withUnit("deg/s");
  p.add("start_position", &UavConfig::start_position, "take-off position; default: a corner of the workspace")
      .withUnit("m");
  p.add("start_yaw_deg", &UavConfig::start_yaw_deg, "take-off heading").range(-360, 360).withUnit("deg");
}

void MapConfig::declareParameters(ParamBinder<MapConfig>& p) {
  p.add("resolution_m", &MapConfig::resolution_m, "leaf size of the octree (thesis: 0.025)")
      .range(0.001, 1.0)
      .withUnit("m");
  p.add("prob_hit", &MapConfig::prob_hit, "P(occupied | hit) of the sensor model").range(0.5001, 0.9999);
  p.add("prob_miss", &MapConfig::prob_miss, "P(occupied | ray passed) of the sensor model").range(0.0001, 0.4999);
  p.add("clamp_min", &MapConfig::clamp_min, "lower clamping of a cell's probability").range(0.0001, 0.5);
  p.add("clamp_max", &MapConfig::clamp_max, "upper clamping of a cell's probability").range(0.5, 0.9999);
  p.add("max_range_m", &MapConfig::max_range_m, "insertion range limit; < 0: the camera's far_m").withUnit("m");
  p.choice("prior", &MapConfig::prior, {{"none", MapPrior::None}, {"environment", MapPrior::Environment}},
           "initial map: none, or environment (the scene without the target, as occupied cells)");
  p.add("help_clouds", &MapConfig::help_clouds,
        "insert the help clouds into the map too, each at its estimated pose (the thesis updates the map with the main "
        "cloud only)");
  p.require(
      "clamp_min < clamp_max", [](const MapConfig& m) { return m.clamp_min < m.clamp_max; }, &MapConfig::clamp_min,
      &MapConfig::clamp_max);
}

MapOptions MapConfig::options(double camera_far_m) const {
  MapOptions o;
  o.resolution_m = resolution_m;
  o.prob_hit = prob_hit;
  o.prob_miss = prob_miss;
  o.clamp_min = clamp_min;
  o.clamp_max = clamp_max;
  o.max_range_m = max_range_m < 0 ? camera_far_m : max_range_m;
  return o;
}

void WorkspaceConfig::declareParameters(ParamBinder<WorkspaceConfig>& p) {
  p.add("min", &WorkspaceConfig::min, "lowest corner of the box the UAV may fly in; default: the scene's")
      .withUnit("m");
  p.add("max", &WorkspaceConfig::max, "highest corner; default: the scene's").withUnit("m");
  p.require(
      "min and max are given together", [](const WorkspaceConfig& w) { return bool(w.min) == bool(w.max); },
      &WorkspaceConfig::min, &WorkspaceConfig::max);
  p.require(
      "min < max on every axis",
      [](const WorkspaceConfig& w) { return !w.min || !w.max || (w.min->array() < w.max->array()).all(); },
      &WorkspaceConfig::min, &WorkspaceConfig::max);
}

void OutputConfig::declareParameters(ParamBinder<OutputConfig>& p) {
  p.add("save_clouds", &OutputConfig::save_clouds, "write every captured cloud as PCD under clouds/");
  p.add("save_map", &OutputConfig::save_map, "write map_final.bt");
  p.add("save_views", &OutputConfig::save_views, "write views.csv with every evaluated view");
}

void TerminationConfig::declareParameters(ParamBinder<TerminationConfig>& p) {
  p.add("max_views", &TerminationConfig::max_views, "stop after this many main clouds (next best views)")
      .range(1, 10000);
  p.add("min_gain", &TerminationConfig::min_gain,
        "from the second view on, stop when the best score is at or below this")
      .atLeast(0.0);
  p.add("min_unknown_change", &TerminationConfig::min_unknown_change,
        "stop when a view changes fewer unknown target cells than this")
      .atLeast(0);
  p.add("plan_attempts", &TerminationConfig::plan_attempts,
        "when no path reaches the best view, try this many candidates in score order")
      .range(1, 1000);
}

std::string MissionConfig::where(const std::string& key) const {
  auto it = locations.find(key);
  if (it != locations.end()) return it->second;
  return source.empty() ? "(defaults)" : source;
}

bool isFileSafeName(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.size() > 200) return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') return false;
  return true;
}

void Budget::declareParameters(ParamBinder<Budget>& p) {
  p.add("memory_mb", &Budget::memory_mb,
        "estimated memory a mission may take for map snapshots, distance fields and view lists")
      .range(1, 1e7)
      .withUnit("MiB");
  p.add("max_target_cells", &Budget::max_target_cells, "cells the target volume may hold at the map's resolution")
      .range(1, 1e12);
  p.add("max_views_per_step", &Budget::max_views_per_step, "views an optimizer may evaluate in one step")
      .range(1, 1e12);
}

void TopLevelConfig::declareParameters(ParamBinder<TopLevelConfig>& p) {
  p.add("name", &TopLevelConfig::name, "mission name (letters, digits, . - _); default: the config file's stem");
  p.require(
      "name is a file name (letters, digits, '.', '-', '_'; not '.' or '..')",
      [](const TopLevelConfig& t) { return t.name.empty() || isFileSafeName(t.name); }, &TopLevelConfig::name);
  p.add("seed", &TopLevelConfig::seed, "seed of every random choice").atLeast(0);
  p.add("threads", &TopLevelConfig::threads, "worker threads; 0 = all cores").range(0, 1024);
}

const char* defaultPluginType(Role role) {
  switch (role) {
    case Role::Initializer:
      return "circular";
    case Role::Scorer:
      return "gaussian";
    case Role::Optimizer:
      return "hill_climb";
    case Role::PathPlanner:
      return "circular_waypoints";
    case Role::CollisionChecker:
      return "octomap_clearance";
    case Role::Executor:
      return "sim_uav";
    case Role::Modeler:
      return "pose_icp";
  }
  return "";
}

ParamSet validateParams(const ParamSchema& schema, const YAML::Node& node, const std::string& source,
                        const std::string& path, const std::vector<std::string>& skip, const PluginRegistry* registry,
                        const std::string& owner) {
  Source src{source, {}, registry};
  return validate(schema, node, src, path, skip, !owner.empty() ? owner : path.empty() ? "the top level" : path);
}

Override parseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": expected key.path=value (e.g. --set scorer.sigma=0.2)");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

// Whole blocks first, then the keys inside them, so that `--set optimizer.n=8 --set
// optimizer=exhaustive_grid` keeps n = 8 whatever the order (a block replaced after a key was
// set inside it would drop the key without a word). The same key twice is a mistake.
std::vector<Override> orderedOverrides(const std::vector<Override>& in) {
  std::map<std::string, const Override*> seen;
  for (const auto& o : in) {
    auto [it, fresh] = seen.emplace(o.key, &o);
    if (!fresh)
      throw ConfigError("--set " + o.key + " is given twice (" + it->second->value + ", then " + o.value +
                        "); give each key once");
  }
  std::vector<Override> out = in;
  std::stable_sort(out.begin(), out.end(), [](const Override& a, const Override& b) {
    return std::count(a.key.begin(), a.key.end(), '.') < std::count(b.key.begin(), b.key.end(), '.');
  });
  return out;
}

void applyOverride(YAML::Node& root, const Override& o) {
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  std::string p;
  while (std::getline(ss, p, '.')) {
    if (p.empty()) throw ConfigError("--set " + o.key + "=" + o.value + ": empty component in key");
    parts.push_back(p);
  }
  YAML::Node value;
  try {
    value = parseYaml(o.value, "--set " + o.key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (in --set " + o.key + "=" + o.value + ")");
  }
  // Walk by reassigning a node handle; yaml-cpp nodes are references into the tree.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && next.IsScalar() && i == 0) {
      // `scorer: gaussian` shorthand: expand so that scorer.sigma can be set.
      YAML::Node m(YAML::NodeType::Map);
      m["type"] = next.Scalar();
      chain.back()[parts[i]] = m;
      next = chain.back()[parts[i]];
    } else if (next.IsDefined() && !next.IsMap() && !next.IsNull()) {
      throw ConfigError("--set " + o.key + ": '" + parts[i] + "' is not a mapping");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

MissionConfig build(YAML::Node root, Source src, const PluginRegistry& registry) {
  MissionConfig cfg;
  cfg.source = src.file;
  src.locations = &cfg.locations;
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) fail(src, root, "", "the config must be a mapping of sections (scene, scorer, ...)");

  std::vector<std::string> known = kSectionNames;
  known.insert(known.end(), kScalarKeys.begin(), kScalarKeys.end());
  for (int r = 0; r < kRoleCount; ++r) known.push_back(toString(static_cast<Role>(r)));
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      std::string all;
      for (const auto& n : known) all += (all.empty() ? "" : ", ") + n;
      fail(src, kv.first, k, "unknown key '" + k + "'" + suggestion(k, known) + " (top level accepts: " + all + ")");
    }
  }

  // Top-level scalars.
  static const ParamSchema top = schemaOf<TopLevelConfig>();
  YAML::Node scalars(YAML::NodeType::Map);
  for (const auto& k : kScalarKeys)
    if (root[k]) scalars[k] = root[k];
  TopLevelConfig tl;
  top.apply(&tl, validate(top, scalars, src, "", {}, "top level"));
  cfg.name = tl.name;
  if (cfg.name.empty()) cfg.name = src.file.empty() ? "mission" : std::filesystem::path(src.file).stem().string();
  cfg.seed = static_cast<std::uint64_t>(tl.seed);
  cfg.threads = tl.threads;

  for (const auto& section : kSectionNames)
    cfg.sections[section] = validate(CoreSections::schema(section), root[section], src, section, {}, section);
  auto read = [&](const std::string& section, void* into) {
    CoreSections::schema(section).apply(into, cfg.sections[section]);
  };
  read("scene", &cfg.scene);
  read("target", &cfg.target);
  read("camera", &cfg.camera);
  read("uav", &cfg.uav);
  read("map", &cfg.map);
  read("workspace", &cfg.workspace);
  read("output", &cfg.output);
  read("termination", &cfg.termination);
  read("budget", &cfg.budget);

  // Across sections: without a scene nothing else says where the UAV may fly or what to model.
  if (cfg.scene.none()) {
    const YAML::Node at = root["scene"] ? root["scene"] : root;
    if (!cfg.workspace.min)
      fail(src, at, "workspace",
           "scene.name = none needs workspace.min and workspace.max (no scene to take them from)");
    if (!cfg.target.center || !cfg.target.radius_m || !cfg.target.height_m)
      fail(src, at, "target",
           "scene.name = none needs target.center, target.radius_m and target.height_m (no scene to take them from)");
    if (cfg.map.prior == MapPrior::Environment)
      fail(src, root["map"] && root["map"]["prior"] ? root["map"]["prior"] : at, "map.prior",
           "map.prior = environment needs a scene (the environment is the scene without the target)");
  }

  for (int r = 0; r < kRoleCount; ++r) {
    const Role role = static_cast<Role>(r);
    const std::string rn = toString(role);
    YAML::Node block = root[rn];
    PluginConfig& rc = cfg.roles[r];
    rc.type = defaultPluginType(role);
    if (block && block.IsScalar()) {
      rc.type = block.Scalar();
      block = YAML::Node(YAML::NodeType::Map);
    } else if (block && block.IsMap() && block["type"]) {
      if (!block["type"].IsScalar()) fail(src, block["type"], rn + ".type", rn + ".type: expected a plugin name");
      rc.type = block["type"].Scalar();
    } else if (block && !block.IsMap() && !block.IsNull()) {
      fail(src, block, rn, rn + ": expected a mapping {type: NAME, ...parameters} or a plugin name");
    }
    const PluginInfo* info = registry.tryFind(role, rc.type);
    if (!info) {
      std::string avail;
      std::vector<std::string> names;
      for (const auto* p : registry.plugins(role)) {
        avail += (avail.empty() ? "" : ", ") + p->name;
        names.push_back(p->name);
      }
      const YAML::Node at = (block && block.IsMap() && block["type"]) ? block["type"] : root[rn];
      std::string msg = "unknown " + rn + " '" + rc.type + "'" + suggestion(rc.type, names) +
                        "; available: " + (avail.empty() ? "(none)" : avail);
      const std::string why = registry.whyMissing(role, rc.type);
      if (!why.empty()) msg += " (" + why + ")";
      fail(src, at ? at : root, rn + ".type", msg);
    }
    rc.info = info;
    rc.params = validate(info->schema, block, src, rn, {"type"}, rc.type + " " + rn);
  }
  return cfg;
}

}  // namespace

namespace {
MissionConfig fromNode(YAML::Node root, const std::string& source_name, const PluginRegistry& registry,
                       const std::vector<Override>& overrides) {
  Source src{source_name, {}, &registry};
  if (root.IsDefined() && !root.IsNull() && !root.IsMap())
    fail(src, root, "", "the config must be a mapping of sections (scene, scorer, ...)");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : orderedOverrides(overrides)) {
    applyOverride(root, o);
    src.overridden.insert(o.key);
  }
  return build(root, src, registry);
}
}  // namespace

MissionConfig parseConfig(const std::string& text, const std::string& source_name, const PluginRegistry& registry,
                          const std::vector<Override>& overrides) {
  return fromNode(parseYaml(text, source_name), source_name, registry, overrides);
}

MissionConfig loadConfig(const std::string& path, const PluginRegistry& registry,
                         const std::vector<Override>& overrides) {
  return fromNode(loadYamlFile(path, "config file"), path, registry, overrides);
}

YAML::Node MissionConfig::resolved() const {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = name;
  n["seed"] = seed;
  n["threads"] = threads;
  for (const auto& s : CoreSections::names()) n[s] = sections.at(s).toYaml(CoreSections::schema(s));
  for (int r = 0; r < kRoleCount; ++r) {
    const PluginConfig& rc = roles[r];
    YAML::Node block(YAML::NodeType::Map);
    block["type"] = rc.type;
    if (rc.info) {
      YAML::Node p = rc.params.toYaml(rc.info->schema);
      for (const auto& kv : p) block[kv.first] = kv.second;
    }
    n[toString(static_cast<Role>(r))] = block;
  }
  return n;
}

}  // namespace vantage
