#pragma once
// Runs a plan's missions as child `vantage run` processes, `jobs` at a time, into a database.
#include <string>
#include <vector>

#include "vantage/experiments/sweep_plan.hpp"

namespace vantage::experiments {

struct SweepOptions {
  std::string out_dir;
  int jobs = 0;               ///< concurrent missions; 0 = the cores
  int shard = 0, shards = 1;  ///< run only the flights (flightsOf) with index % shards == shard
  bool retry_failed = false;
  bool rerun_changed = false;  ///< runs recorded with another config or version: run again (else refuse)
  bool quiet = false;          ///< no progress line
  /// Once the sweep's last run is recorded, write its report (out_dir/report/, what `vantage report
  /// out_dir` writes) as a job of the pool: a child `vantage report`, its output in out_dir/report.out.
  bool report = false;
  /// The `vantage` executable each run starts; "" = this process's own (a host that is not
  /// the CLI, such as python3 importing the module, names it).
  std::string program;
};

struct SweepOutcome {
  std::size_t total = 0, skipped = 0, succeeded = 0, failed = 0;
  bool interrupted = false;
  std::string database;
  bool reported = false;     ///< options.report: the report was written
  std::string report_error;  ///< options.report: why it was not (the child's last line), if it failed
};

/// Runs that differ only in their modeller (`modeler` or `modeler.*` overrides) fly one flight:
/// `flight` holds the overrides they share (all but the modeller's), in the runs' order.
struct SweepFlight {
  std::vector<const SweepRun*> runs;
  std::vector<Override> flight;
};
/// The runs' flights, in the order of each flight's first run.
std::vector<SweepFlight> flightsOf(const std::vector<const SweepRun*>& runs);

/// The environment each run's process starts with: `env` (the sweep's, as `environ` holds it),
/// with glibc's malloc asked to back its memory with transparent huge pages
/// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, appended to any tunables already set) unless `env`
/// already says how (glibc.malloc.hugetlb=0 turns it off). The same numbers in fewer seconds
/// (the reproduction 238 -> 206 s, docs/performance.md); ignored where the kernel has no huge pages.
std::vector<std::string> childEnvironment(const char* const* env);

/// Runs the plan's runs that the database does not hold yet, each as a child `vantage run` in
/// out_dir/runs/<id>/, and records each finished run in one transaction. SIGINT/SIGTERM stop it
/// cleanly: runs in flight are lost, nothing is half-recorded.
SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& options);

/// Several sweeps as one pool of `options[0].jobs` missions (each into its own options[i].out_dir
/// and database): their flights queued sweep after sweep, so the cores one sweep's last runs leave
/// idle start the next one's first. Every database is opened, and every refusal made, before any
/// run starts; two sweeps into one folder are refused. The same runs and numbers as runSweep on
/// each in turn.
std::vector<SweepOutcome> runSweeps(const std::vector<SweepPlan>& plans, const std::vector<SweepOptions>& options);

}  // namespace vantage::experiments
