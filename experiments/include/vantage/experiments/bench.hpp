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
  int vdb_subset = 6000;        ///< views of the sweep OpenVDB's DDA scores (the second peer)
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
  // The second peer: the same map as an OpenVDB grid, rays marched by its DDA, on a subset.
  std::size_t vdb_views = 0;
  double vdb_s_per_view = 0, vdb_ratio = 0;  ///< ratio: OpenVDB's time per view over the fast engine's
  double vdb_max_rel_diff = 0, vdb_build_s = 0, vdb_mib = 0;
  // (d) a visibility-weighted gain (occlusion_aware's kernel) over the whole sweep, same threads:
  // leaping through space of one probability in front of the target against walking every cell.
  double visibility_walk_s = 0, visibility_leap_s = 0, visibility_ratio = 0, visibility_max_rel_diff = 0;
  double visibility_walk_steps = 0, visibility_leap_steps = 0;  ///< voxel steps (leaps count as steps)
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

/// `vantage bench scale`: how view scoring and map updates grow with the map resolution, the
/// target's size and the rays per view, each against OctoMap's way at the same point. The scene
/// is a box target (w x w/2 x w) on a floor four times as wide (at least 4 m): w = 0.3 m a
/// statue, 10 m a house facade in a 40 x 40 m scene; 24 views on a circle of radius w + 1 m.
struct BenchScaleOptions {
  std::vector<double> resolutions_m = {0.05, 0.025, 0.01};  ///< at target_m[0], ray_steps[0]
  std::vector<double> targets_m = {0.3, 2.0, 10.0};         ///< at resolution 0.05 m, ray_steps[0]
  std::vector<int> ray_steps = {10, 5, 2, 1};               ///< 640 x 480 / step rays; at 0.3 m, 0.025 m
  int reference_views = 4;                                  ///< views OctoMap's way scores per point (it is slow)
  int threads = 0;                                          ///< 0: all cores
  std::uint64_t seed = 1;
};

struct ScalePoint {
  std::string varies;  ///< "resolution", "target" or "rays"
  double resolution_m = 0, target_m = 0;
  int rays_w = 0, rays_h = 0;
  std::size_t cloud_points = 0;
  double map_update_s = 0, map_update_octomap_s = 0;
  bool same_map = false;
  std::size_t views = 0, reference_views = 0;
  double s_per_view = 0, octomap_s_per_view = 0;
  double rays_per_view = 0, voxel_steps_per_view = 0;  ///< fast engine
  std::size_t snapshot_cells = 0;
  double snapshot_mib = 0, octree_mib = 0;
  double max_rel_diff = 0;                                ///< fast vs reference scores
  double vdb_s_per_view = 0, vdb_max_rel_diff = 0;        ///< OpenVDB's DDA on all the views
  double vdb_mib = 0, vdb_build_s = 0;                    ///< its grid of the same map
  double sparse_s_per_view = 0, sparse_max_rel_diff = 0;  ///< Vantage on its sparse snapshot
  double sparse_mib = 0;
};

struct BenchScaleResult {
  int threads = 0;
  std::vector<ScalePoint> points;
  double peak_rss_mib = 0;  ///< the process's, at the end
};

BenchScaleResult benchScale(const BenchScaleOptions& options);
std::string toJson(const BenchScaleResult& r);
std::string toText(const BenchScaleResult& r);
std::string toJson(const BenchMissionResult& r);
std::string toText(const BenchMissionResult& r);
std::string toJson(const BenchEvalResult& r);
std::string toText(const BenchEvalResult& r);

}  // namespace vantage::experiments
