#pragma once
// `vantage bench eval`: the view-evaluation benchmark of docs/performance.md.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vantage {
class PluginRegistry;
}

namespace vantage::experiments {

struct BenchEvalOptions {
  int threads = 0;              ///< 0 = all cores; both engines use the same count
  int reference_subset = 300;   ///< views of the sweep scored by the reference, then scaled up
  int single_view_repeats = 5;  ///< passes over the 24 initial views for the one-view timing
  int grid_n = 14;              ///< the validation set: 24 x n^3 views
  std::uint64_t seed = 1;
};

struct BenchEvalResult {
  int threads = 1;
  std::size_t sweep_views = 0;
  // (a) one view at a time (the 24 initial views, near the target), one thread each.
  double one_view_reference_s = 0, one_view_fast_s = 0, one_view_ratio = 0;
  // (b) the validation set on `threads`: per view over the sweep; the reference from a subset.
  double reference_s_per_view = 0, fast_s_per_view = 0, ratio = 0;
  double sweep_s = 0;            ///< full sweep, fast engine
  double reference_sweep_s = 0;  ///< estimated: reference_s_per_view * sweep_views
  double rays_per_s = 0, voxel_steps_per_s = 0;
  double max_rel_diff = 0;  ///< fast vs reference over the subset
  std::size_t cloud_points = 0;
  double map_update_octomap_s = 0, map_update_s = 0;
  bool map_update_same = false;
};

BenchEvalResult benchEval(const BenchEvalOptions& options);

/// `vantage bench mission`: one mission run `repeats` times in this process, outputs written to
/// a scratch folder (writing is a stage too), wall time per stage as the median over the runs.
struct BenchMissionOptions {
  std::string config = "configs/thesis.yaml";
  int repeats = 3;
};

struct BenchMissionResult {
  std::string config, mission;
  std::uint64_t seed = 0;
  int repeats = 0;
  std::vector<double> totals_s;                                ///< per run
  std::vector<std::pair<std::string, double>> median_stage_s;  ///< stage -> median seconds
  double median_total_s = 0;
  bool same_numbers = true;                ///< every run gave the same summary figures (determinism)
  double chamfer_m = -1, fscore_5mm = -1;  // -1: not measured
  std::string status;
};

BenchMissionResult benchMission(const BenchMissionOptions& options, const vantage::PluginRegistry& registry);
std::string toJson(const BenchMissionResult& r);
std::string toText(const BenchMissionResult& r);
std::string toJson(const BenchEvalResult& r);
std::string toText(const BenchEvalResult& r);

}  // namespace vantage::experiments
