#pragma once
// Ablation studies: many missions from one sweep file, in parallel, resumable, into SQLite.
#include <string>
#include <vector>

#include "vantage/config.hpp"

namespace vantage {

class PluginRegistry;

struct SweepRun {
  std::string id;                                      ///< unique, file-system safe, deterministic
  std::string variant;                                 ///< named variant ("" when none)
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  ///< swept key -> value (YAML text)
  std::vector<Override> overrides;                     ///< everything set on the base config
};

struct SweepPlan {
  std::string name;
  std::string file;          ///< the sweep file
  std::string base;          ///< the base mission config
  std::vector<std::string> axes;  ///< swept keys, in file order ("variant" first when variants exist)
  std::vector<SweepRun> runs;
};

/// Reads a sweep file and expands it into runs; every run's config is validated against the
/// registry before anything runs (ConfigError naming the run and the key).
SweepPlan loadSweep(const std::string& file, const PluginRegistry& registry);

struct SweepOptions {
  std::string out_dir;
  int jobs = 0;             ///< concurrent missions; 0 = the cores
  int shard = 0, shards = 1;  ///< run only runs with index % shards == shard
  bool retry_failed = false;
  bool quiet = false;       ///< no progress line
};

struct SweepOutcome {
  std::size_t total = 0, skipped = 0, succeeded = 0, failed = 0;
  bool interrupted = false;
  std::string database;
};

/// Runs the plan's runs that the database does not hold yet, `jobs` at a time, each as a child
/// `vantage run` process in out_dir/runs/<id>/; records each finished run in one transaction.
/// SIGINT/SIGTERM stop it cleanly: runs in flight are lost, nothing is half-recorded.
SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& options);

/// Writes out_dir/slurm/sweep.sbatch (a job array, one task per shard) and returns its path.
std::string writeSlurmScript(const SweepPlan& plan, const std::string& out_dir, int shards, int cpus_per_task);

/// `vantage report DIR`: merges every SQLite file of the sweep, groups runs by their swept
/// values (seeds pooled) and writes DIR/report/{summary.md, summary.csv, curves.csv} and plots.
/// Returns the Markdown table.
std::string writeReport(const std::string& out_dir, bool plots);

}  // namespace vantage
