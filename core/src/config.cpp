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

namespace vantage {

namespace {

struct Source {
  std::string file;
  std::set<std::string> overridden;  // dotted keys set by --set
  const PluginRegistry* registry = nullptr;  // for Plugin-typed parameters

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
    case ParamType::Bool: return "a bool (true/false)";
    case ParamType::Int: return "an integer";
    case ParamType::Double: return "a number";
    case ParamType::String: return "a string";
    case ParamType::Vector3: return "a list of 3 numbers [x, y, z]";
    case ParamType::Plugin: return "a plugin: a name or {type: NAME, ...parameters}";
  }
  return "?";
}

ParamSet validate(const ParamSchema& schema, const YAML::Node& node, const Source& src, const std::string& path,
                  const std::vector<std::string>& skip, const std::string& owner);

// A nested plugin: `NAME` or {type: NAME, ...}, validated against that plugin's schema.
NestedPluginPtr nestedPlugin(const ParamSpec& spec, const YAML::Node& v, const Source& src, const std::string& key) {
  const Role role = static_cast<Role>(spec.plugin_role);
  if (!src.registry) fail(src, v, key, key + ": plugin parameters need the plugin registry");
  std::string type = spec.plugin_default;
  YAML::Node params;
  if (v && v.IsScalar()) {
    type = v.Scalar();
  } else if (v && v.IsMap()) {
    if (v["type"]) type = v["type"].as<std::string>();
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
         "unknown " + std::string(toString(role)) + " '" + type + "'" + suggestion(type, names) + "; available: " + avail);
  }
  auto np = std::make_shared<NestedPlugin>();
  np->type = type;
  np->schema = &info->schema;
  np->params = validate(info->schema, params, src, key, {"type"}, type + " " + toString(role));
  return np;
}

ParamValue convert(const ParamSpec& spec, const YAML::Node& v, const Source& src, const std::string& key) {
  if (spec.type == ParamType::Plugin) return nestedPlugin(spec, v, src, key);
  const bool shape_ok = spec.type == ParamType::Vector3 ? (v.IsSequence() && v.size() == 3) : v.IsScalar();
  try {
    if (shape_ok) {
      switch (spec.type) {
        case ParamType::Bool: return v.as<bool>();
        case ParamType::Int: return v.as<long long>();
        case ParamType::Double: return v.as<double>();
        case ParamType::String: return v.Scalar();
        case ParamType::Vector3: return Eigen::Vector3d(v[0].as<double>(), v[1].as<double>(), v[2].as<double>());
        case ParamType::Plugin: break;
      }
    }
  } catch (const YAML::BadConversion&) {
  }
  fail(src, v, key, key + " = " + scalarText(v) + ": expected " + expectedText(spec.type));
}

ParamSet validate(const ParamSchema& schema, const YAML::Node& node, const Source& src, const std::string& path,
                  const std::vector<std::string>& skip, const std::string& owner) {
  ParamSet set(schema);
  if ((!node || node.IsNull()) && src.registry) {
    for (const auto& spec : schema.specs())
      if (spec.type == ParamType::Plugin)
        set.set(spec.name, nestedPlugin(spec, YAML::Node(), src, path.empty() ? spec.name : path + "." + spec.name));
    return set;
  }
  if (!node || node.IsNull()) return set;
  if (!node.IsMap()) fail(src, node, path, path + " = " + scalarText(node) + ": expected a mapping of parameters");
  std::vector<std::string> names;
  for (const auto& s : schema.specs()) names.push_back(s.name);
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    const std::string key = path.empty() ? k : path + "." + k;
    if (std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
    const ParamSpec* spec = schema.find(k);
    if (!spec)
      fail(src, kv.first, key,
           "unknown key '" + key + "'" + suggestion(k, names) + " (" + owner + " accepts: " + schema.names() + ")");
    ParamValue value = convert(*spec, kv.second, src, key);
    const std::string violated = spec->check(value);
    if (!violated.empty())
      fail(src, kv.second, key, key + " = " + formatValue(value) + ". Violated constraint: " + violated);
    set.set(k, std::move(value));
  }
  // Plugin-typed parameters left out take their default plugin with its defaults.
  for (const auto& spec : schema.specs())
    if (spec.type == ParamType::Plugin && !set.has(spec.name) && src.registry)
      set.set(spec.name, nestedPlugin(spec, YAML::Node(), src, path.empty() ? spec.name : path + "." + spec.name));
  return set;
}

ParamSchema sceneSchema() {
  ParamSchema s;
  std::vector<std::string> scenes = sim::builtinScenes();
  scenes.push_back("file");
  s.addString("name", "thesis_validation", "built-in scene, or 'file' to load `file`").oneOf(scenes);
  std::vector<std::string> objects = sim::cageObjects();
  s.addString("object", "cereal", "object of the cage scene (Table 5.4)").oneOf(objects);
  s.addString("object_mesh", "", "mesh file (PLY/OBJ/OFF/STL) replacing the procedural target, scaled to its size");
  s.addString("object_mesh_up", "z", "the mesh file's up axis (the Stanford bunny and dragon are y-up)").oneOf({"z", "y"});
  s.addString("file", "", "scene file (YAML) when name is 'file'; relative to the config's folder");
  return s;
}

ParamSchema targetSchema() {
  ParamSchema s;
  s.addOptional("center", ParamType::Vector3, "centre of the object's bounding cylinder; default: the scene's target")
      .withUnit("m");
  s.addOptional("radius_m", ParamType::Double, "rough radius of the object; default: the scene's target")
      .range(0.001, 10).withUnit("m");
  s.addOptional("height_m", ParamType::Double, "rough height of the object; default: the scene's target")
      .range(0.001, 10).withUnit("m");
  s.addDouble("scale", 1.5, "target volume = scale x the object's rough size (thesis: 1.5)").range(1.0, 10.0);
  s.addString("shape", "cube", "cube: edge scale*max(2r, h); per_axis: scale*(2r, 2r, h)").oneOf({"cube", "per_axis"});
  return s;
}

ParamSchema cameraSchema() {
  ParamSchema s;
  s.addDouble("hfov_deg", 54.0, "horizontal field of view (Primesense: 54)").range(1, 179).withUnit("deg");
  s.addDouble("vfov_deg", 45.0, "vertical field of view (Primesense: 45)").range(1, 179).withUnit("deg");
  s.addInt("width", 640, "image width").range(1, 10000).withUnit("px");
  s.addInt("height", 480, "image height").range(1, 10000).withUnit("px");
  s.addDouble("near_m", 0.35, "no depth return closer than this").range(0.01, 100).withUnit("m");
  s.addDouble("far_m", 3.0, "no depth return beyond this; scorer rays stop here").range(0.02, 100).withUnit("m");
  s.addInt("ray_step_px", 10, "scorers cast one ray per ray_step_px x ray_step_px pixels").range(1, 1000).withUnit("px");
  return s;
}

ParamSchema uavSchema() {
  ParamSchema s;
  s.addDouble("radius_m", 0.2, "bounding-sphere radius of the airframe").range(0.0, 5).withUnit("m");
  s.addDouble("max_speed_mps", 0.5, "cruise speed").range(0.01, 50).withUnit("m/s");
  s.addDouble("max_yaw_rate_dps", 30.0, "yaw rate").range(0.1, 720).withUnit("deg/s");
  s.addOptional("start_position", ParamType::Vector3, "take-off position; default: the scene's").withUnit("m");
  s.addDouble("start_yaw_deg", 0.0, "take-off heading").range(-360, 360).withUnit("deg");
  return s;
}

ParamSchema mapSchema() {
  ParamSchema s;
  s.addDouble("resolution_m", 0.025, "leaf size of the octree (thesis: 0.025)").range(0.001, 1.0).withUnit("m");
  s.addDouble("prob_hit", 0.7, "P(occupied | hit) of the sensor model").range(0.5001, 0.9999);
  s.addDouble("prob_miss", 0.4, "P(occupied | ray passed) of the sensor model").range(0.0001, 0.4999);
  s.addDouble("clamp_min", 0.1192, "lower clamping of a cell's probability").range(0.0001, 0.5);
  s.addDouble("clamp_max", 0.971, "upper clamping of a cell's probability").range(0.5, 0.9999);
  s.addDouble("max_range_m", -1.0, "insertion range limit; < 0: the camera's far_m").withUnit("m");
  s.addString("prior", "none", "initial map: none, or environment (the scene without the target, as occupied cells)")
      .oneOf({"none", "environment"});
  return s;
}

ParamSchema outputSchema() {
  ParamSchema s;
  s.addBool("save_clouds", true, "write every captured cloud as PCD under clouds/");
  s.addBool("save_map", true, "write map_final.bt");
  s.addBool("save_views", true, "write views.csv with every evaluated view");
  return s;
}

ParamSchema terminationSchema() {
  ParamSchema s;
  s.addInt("max_views", 5, "stop after this many main clouds (next best views)").range(1, 10000);
  s.addDouble("min_gain", 0.0, "from the second view on, stop when the best score is at or below this").atLeast(0.0);
  s.addInt("min_unknown_change", 0, "stop when a view changes fewer unknown target cells than this").atLeast(0);
  s.addInt("plan_attempts", 5, "when no path reaches the best view, try this many candidates in score order")
      .range(1, 1000);
  return s;
}

const std::vector<std::string> kSectionNames = {"scene", "target", "camera", "uav", "map", "output", "termination"};
const std::vector<std::string> kScalarKeys = {"name", "seed", "threads"};

}  // namespace

const std::vector<std::string>& CoreSections::names() { return kSectionNames; }

const ParamSchema& CoreSections::schema(const std::string& section) {
  static const std::map<std::string, ParamSchema> schemas = {
      {"scene", sceneSchema()},   {"target", targetSchema()}, {"camera", cameraSchema()},
      {"uav", uavSchema()},       {"map", mapSchema()},       {"output", outputSchema()},
      {"termination", terminationSchema()}};
  return schemas.at(section);
}

const char* defaultPluginType(Role role) {
  switch (role) {
    case Role::Initializer: return "circular";
    case Role::Scorer: return "gaussian";
    case Role::Optimizer: return "hill_climb";
    case Role::PathPlanner: return "circular_waypoints";
    case Role::CollisionChecker: return "octomap_clearance";
    case Role::Executor: return "sim_uav";
    case Role::Modeler: return "pose_icp";
  }
  return "";
}

ParamSet validateParams(const ParamSchema& schema, const YAML::Node& node, const std::string& source,
                        const std::string& path, const std::vector<std::string>& skip, const PluginRegistry* registry) {
  Source src{source, {}, registry};
  return validate(schema, node, src, path, skip, path);
}

Override parseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": expected key.path=value (e.g. --set scorer.sigma=0.2)");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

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
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + o.key + "=" + o.value + ": value is not valid YAML: " + e.msg);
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

MissionConfig build(YAML::Node root, const Source& src, const PluginRegistry& registry) {
  MissionConfig cfg;
  cfg.source = src.file;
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
  ParamSchema top;
  top.addString("name", "", "mission name");
  top.addInt("seed", 1, "seed of every random choice").atLeast(0);
  top.addInt("threads", 0, "worker threads; 0 = all cores").range(0, 1024);
  YAML::Node scalars(YAML::NodeType::Map);
  for (const auto& k : kScalarKeys)
    if (root[k]) scalars[k] = root[k];
  ParamSet ts = validate(top, scalars, src, "", {}, "top level");
  cfg.name = ts.getString("name");
  if (cfg.name.empty()) cfg.name = src.file.empty() ? "mission" : std::filesystem::path(src.file).stem().string();
  cfg.seed = static_cast<std::uint64_t>(ts.getInt("seed"));
  cfg.threads = static_cast<int>(ts.getInt("threads"));

  for (const auto& section : kSectionNames)
    cfg.sections[section] = validate(CoreSections::schema(section), root[section], src, section, {}, section);

  // Cross-field constraints.
  const ParamSet& map = cfg.sections["map"];
  if (map.getDouble("clamp_min") >= map.getDouble("clamp_max"))
    fail(src, root["map"]["clamp_min"], "map.clamp_min",
         "map.clamp_min = " + formatValue(map.getDouble("clamp_min")) +
             ". Violated constraint: clamp_min < clamp_max (" + formatValue(map.getDouble("clamp_max")) + ")");
  const ParamSet& cam = cfg.sections["camera"];
  if (cam.getDouble("far_m") <= cam.getDouble("near_m"))
    fail(src, root["camera"]["far_m"], "camera.far_m",
         "camera.far_m = " + formatValue(cam.getDouble("far_m")) + ". Violated constraint: far_m > near_m (" +
             formatValue(cam.getDouble("near_m")) + ")");
  if (cam.getInt("ray_step_px") > std::min(cam.getInt("width"), cam.getInt("height")))
    fail(src, root["camera"]["ray_step_px"], "camera.ray_step_px",
         "camera.ray_step_px = " + std::to_string(cam.getInt("ray_step_px")) +
             ". Violated constraint: ray_step_px <= min(width, height)");
  const ParamSet& scene = cfg.sections["scene"];
  if (scene.getString("name") == "file" && scene.getString("file").empty())
    fail(src, root["scene"], "scene.file", "scene.name = file needs scene.file (a scene YAML file)");

  for (int r = 0; r < kRoleCount; ++r) {
    const Role role = static_cast<Role>(r);
    const std::string rn = toString(role);
    YAML::Node block = root[rn];
    RoleConfig& rc = cfg.roles[r];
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
      for (const auto* p : registry.plugins(role)) avail += (avail.empty() ? "" : ", ") + p->name;
      std::vector<std::string> names;
      for (const auto* p : registry.plugins(role)) names.push_back(p->name);
      const YAML::Node at = (block && block.IsMap() && block["type"]) ? block["type"] : root[rn];
      fail(src, at ? at : root, rn + ".type",
           "unknown " + rn + " '" + rc.type + "'" + suggestion(rc.type, names) +
               "; available: " + (avail.empty() ? "(none)" : avail));
    }
    rc.plugin = info;
    rc.params = validate(info->schema, block, src, rn, {"type"}, rc.type + " " + rn);
  }
  return cfg;
}

}  // namespace

MissionConfig parseConfig(const std::string& text, const std::string& source_name, const PluginRegistry& registry,
                          const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  Source src{source_name, {}, &registry};
  if (root.IsDefined() && !root.IsNull() && !root.IsMap())
    fail(src, root, "", "the config must be a mapping of sections (scene, scorer, ...)");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : overrides) {
    applyOverride(root, o);
    src.overridden.insert(o.key);
  }
  return build(root, src, registry);
}

MissionConfig loadConfig(const std::string& path, const PluginRegistry& registry, const std::vector<Override>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file (no such file or not readable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseConfig(ss.str(), path, registry, overrides);
}

YAML::Node MissionConfig::resolved() const {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = name;
  n["seed"] = seed;
  n["threads"] = threads;
  for (const auto& s : CoreSections::names()) n[s] = sections.at(s).toYaml(CoreSections::schema(s));
  for (int r = 0; r < kRoleCount; ++r) {
    const RoleConfig& rc = roles[r];
    YAML::Node block(YAML::NodeType::Map);
    block["type"] = rc.type;
    if (rc.plugin) {
      YAML::Node p = rc.params.toYaml(rc.plugin->schema);
      for (const auto& kv : p) block[kv.first] = kv.second;
    }
    n[toString(static_cast<Role>(r))] = block;
  }
  return n;
}

}  // namespace vantage
