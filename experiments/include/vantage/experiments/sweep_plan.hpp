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
};

struct SweepPlan {
  std::string name;
  std::string file;               ///< the sweep file
  std::string base;               ///< the base mission config
  std::vector<std::string> axes;  ///< swept keys, in file order ("variant" first when variants exist)
  std::vector<SweepRun> runs;
};

/// Reads a sweep file and expands it into runs; every run's config is validated against the
/// registry before anything runs (ConfigError naming the run and the key).
SweepPlan loadSweep(const std::string& file, const PluginRegistry& registry);

/// Letters, digits, '.', '-', '_' kept; anything else becomes '_'.
std::string fileSafe(const std::string& s);

}  // namespace vantage::experiments
