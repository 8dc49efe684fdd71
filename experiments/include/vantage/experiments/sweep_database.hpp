#pragma once
// The SQLite file of a sweep (or of one shard): one row per run in `runs`, one per step in
// `iterations`, written in one transaction per run (WAL, so readers never block the writer).
// Its columns come from the output tables (vantage/outputs.hpp), plus the sweep's own: run_id,
// sweep, variant, params, config_hash, error, wall_s, finished_at, and one ax_<key> column per
// swept key.
#include <map>
#include <string>

#include "vantage/experiments/sweep_plan.hpp"

struct sqlite3;

namespace vantage::experiments {

class SweepDatabase {
 public:
  /// Opens or creates the file and its schema for `plan` (adding columns a new axis brings).
  SweepDatabase(const std::string& path, const SweepPlan& plan);
  ~SweepDatabase();
  SweepDatabase(const SweepDatabase&) = delete;
  SweepDatabase& operator=(const SweepDatabase&) = delete;

  /// Runs already recorded (successful ones, and failed ones unless `retry_failed`), each with
  /// the config hash it was recorded under ("" from a database of an earlier version).
  std::map<std::string, std::string> finishedRuns(bool retry_failed);

  /// Records one finished run from its summary.json text ("" when it wrote none). A run whose
  /// process succeeded but whose summary lacks a field is recorded as failed, naming the field.
  /// Returns the status recorded ("success" or "failed") and sets `error` to the reason.
  std::string record(const SweepPlan& plan, const SweepRun& run, const std::string& summary_json, bool process_ok,
                     std::string error, double wall_s, std::string* recorded_error = nullptr);

  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql);
  std::string path_;
  sqlite3* db_ = nullptr;
};

/// "ax_" + the key, file-safe and with '.' and '-' as '_': scorer.type -> ax_scorer_type.
std::string axisColumn(const std::string& axis);

}  // namespace vantage::experiments
