#pragma once
// The mission loop, written once (thesis Algorithm 1): initialize -> score -> optimize -> plan ->
// execute -> update the map -> check termination -> model. Plugins only fill roles.
#include <array>
#include <string>
#include <vector>

#include "vantage/config.hpp"
#include "vantage/geometry.hpp"
#include "vantage/roles/modeler.hpp"

namespace vantage {

class PluginRegistry;

/// Table 5.1's buckets of one step's scores relative to its maximum:
/// A: score = 0, B: (0, 50%], C: (50, 75%], D: (75, 90%], E: > 90%.
std::array<std::size_t, 5> scoreBuckets(const std::vector<double>& scores);

struct IterationRecord {
  int iteration = 0;
  std::size_t unknown_before = 0;  ///< never-observed cells in the target volume
  std::size_t unknown_after = 0;
  std::size_t views_evaluated = 0;  ///< initial views + optimizer evaluations
  std::size_t cache_hits = 0;
  std::array<std::size_t, 5> buckets{};
  double max_score = 0.0;
  View chosen;
  double chosen_score = 0.0;
  int seed_index = -1;
  std::string plan_status;
  std::string optimizer_message;  ///< e.g. NLopt's status
  double path_length_m = 0.0;
  double flight_time_s = 0.0;
  int help_clouds = 0;
  double coverage = -1.0;  ///< surface coverage by all clouds so far (-1 without ground truth)
  double t_score_s = 0, t_optimize_s = 0, t_plan_s = 0, t_execute_s = 0, t_map_s = 0;
};

struct MissionSummary {
  std::string status = "failed";  ///< "success" | "failed"
  std::string reason;             ///< failure reason or why the loop stopped
  std::string termination;        ///< max_views | min_gain | min_unknown_change | plan_failed | ...
  std::uint64_t seed = 0;
  std::size_t unknown_cells_initial = 0;
  std::size_t unknown_cells_final = 0;
  std::size_t target_cells = 0;
  std::size_t views_evaluated = 0;
  std::size_t main_clouds = 0;
  std::size_t help_clouds = 0;
  double path_length_m = 0.0;
  double flight_time_s = 0.0;
  double surface_coverage = -1.0;  ///< -1 when there is no ground truth
  double model_accuracy_m = -1.0;
  double model_completeness_m = -1.0;
  double model_chamfer_m = -1.0;
  std::vector<CloudRegistration> registrations;
  std::vector<IterationRecord> iterations;
  std::vector<std::pair<std::string, double>> stage_seconds;
  double wall_time_s = 0.0;
};

struct RunOptions {
  std::string out_dir;        ///< "" = write nothing
  bool save_clouds = true;
};

/// Runs one mission. Never throws for algorithm outcomes; configuration or plugin errors are
/// recorded in the summary (status "failed", reason) and in summary.json, then rethrown.
MissionSummary runMission(const MissionConfig& config, const PluginRegistry& registry, const RunOptions& options);

}  // namespace vantage
