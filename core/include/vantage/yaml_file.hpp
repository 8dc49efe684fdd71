#pragma once
// Strict YAML input for every file Vantage reads (mission configs, sweep files, scene files):
// a regular file of bounded size, one document, no key twice in a mapping. Each problem is a
// ConfigError with file:line:column.
#include <yaml-cpp/yaml.h>

#include <string>

namespace vantage {

/// Files larger than this are refused before they are read (no config is anywhere near it).
constexpr std::size_t kMaxYamlBytes = 4u << 20;

/// Reads and parses `path`; `what` names the file in messages ("config", "sweep file", ...).
YAML::Node loadYamlFile(const std::string& path, const std::string& what);
/// Parses `text` (from `source`) with the same rules.
YAML::Node parseYaml(const std::string& text, const std::string& source);

}  // namespace vantage
