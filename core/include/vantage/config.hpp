#pragma once
// Mission configuration: YAML with one block per role plus the core sections, validated against
// declared schemas before anything runs.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vantage/parameters.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

class PluginRegistry;
struct PluginInfo;

struct RoleConfig {
  std::string type;  ///< plugin name
  ParamSet params;
  const PluginInfo* plugin = nullptr;
};

/// The core sections and their schemas (scene, target, camera, uav, map, output, termination).
struct CoreSections {
  static const std::vector<std::string>& names();
  static const ParamSchema& schema(const std::string& section);
};

/// Default plugin per role when a config leaves the role out.
const char* defaultPluginType(Role role);

struct MissionConfig {
  std::string source;                       ///< file the config came from ("" for a string)
  std::map<std::string, ParamSet> sections;  ///< core sections, validated, defaults filled in
  std::array<RoleConfig, kRoleCount> roles;
  std::uint64_t seed = 0;
  int threads = 0;  ///< 0 = all cores
  std::string name;  ///< mission name (defaults to the file's stem)

  const ParamSet& section(const std::string& name) const { return sections.at(name); }
  const RoleConfig& role(Role r) const { return roles[static_cast<int>(r)]; }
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
MissionConfig parseConfig(const std::string& yaml_text, const std::string& source_name,
                          const PluginRegistry& registry, const std::vector<Override>& overrides = {});

/// Validates one YAML mapping against a schema; `path` is the dotted prefix of its keys and
/// `skip` lists keys handled elsewhere (e.g. "type").
/// `registry` is needed for Plugin-typed parameters (nested plugins).
ParamSet validateParams(const ParamSchema& schema, const YAML::Node& node, const std::string& source,
                        const std::string& path, const std::vector<std::string>& skip = {},
                        const PluginRegistry* registry = nullptr);

}  // namespace vantage
