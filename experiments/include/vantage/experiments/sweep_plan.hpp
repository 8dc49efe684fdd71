#pragma once
// A sweep file expanded into runs (grid or zip of axes, variants, excludes, seeds), every run's
// config validated before anything runs.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "vantage/config.hpp"

namespace vantage {
class PluginRegistry;
}

namespace vantage::experiments {

struct SweepRun {
  std::string id;       ///< unique, file-system safe, deterministic
  std::string variant;  ///< named variant ("" when none)
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  ///< swept key -> value (YAML text)
  std::vector<Override> overrides;                          ///< everything set on the base config
  /// Hash of the run's resolved config and the Vantage version: a recorded run with another
  /// hash was made by another sweep file, base config or version.
  std::string config_hash;
};

struct SweepPlan {
  std::string name;
  std::string file;               ///< the sweep file
  std::string base;               ///< the base mission config
  std::vector<std::string> axes;  ///< swept keys, in file order ("variant" first when variants exist)
  std::vector<SweepRun> runs;
};

/// Reads a sweep file and expands it into runs; every run's config is validated against the
/// registry, and checked as `vantage validate` does (scene and meshes loaded, plugins configured),
/// before anything runs (ConfigError naming the run and the key). At most `max_runs` runs (a key
/// of the sweep file, default 100000).
struct SweepLoadOptions {
  bool check_missions = true;      ///< run MissionCheck on every run (scene files, meshes, plugins)
  std::uint64_t max_runs_cap = 0;  ///< > 0: refuse more runs than this, whatever max_runs says (fuzzing)
};
SweepPlan loadSweep(const std::string& file, const PluginRegistry& registry, const SweepLoadOptions& options = {});

/// Letters, digits, '.', '-', '_' kept; anything else becomes '_'.
std::string fileSafe(const std::string& s);
/// The last `hex_digits` (1..16) hex digits of the 64-bit FNV-1a hash of `s`.
std::string fnv1aHex(const std::string& s, int hex_digits);

}  // namespace vantage::experiments
