#pragma once
// `vantage view RUN_DIR`: one self-contained HTML page of a run (docs/viewer.md) — the scene's
// ground truth, the map before every step, every evaluated view coloured by its Table 5.1 bucket
// or its score, the flown path and captures, the model cloud, an iteration slider and the
// summary's figures. three.js and the data are inlined; the page opens from disk with no network
// and no server. `vantage run --view` serves the same page while the mission flies (PageServer).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {
class PluginRegistry;
class WorldModel;
struct MissionConfig;
struct MissionProgress;
}  // namespace vantage

namespace vantage::experiments {

/// A file Vantage installs beside the executable (`../share/vantage/<relative>`); empty when
/// there is none.
std::filesystem::path sharedFile(const std::string& relative);
/// The whole file; throws IoError naming it.
std::string readFile(const std::filesystem::path& path);
/// Replaces `key` in an HTML page with `data` as JSON, safe inside a <script> element.
void embedJson(std::string& page, const std::string& key, const nlohmann::json& data);

struct ViewOptions {
  std::string out_file;                   ///< "" = RUN_DIR/view.html
  std::size_t max_model_points = 200000;  ///< the model cloud is thinned to this many points
};

/// Writes the page (atomically) and returns its path. Throws IoError naming the file when the
/// run folder lacks what a run writes (summary.json, config.resolved.yaml) or the viewer's
/// assets are missing.
/// `registry` validates the run's resolved config (the scene is rebuilt from it).
std::string writeView(const std::string& run_dir, const PluginRegistry& registry, const ViewOptions& options = {});
/// The page's data (what writeView embeds): the map history is replayed from the run's clouds.
nlohmann::json viewData(const std::string& run_dir, const PluginRegistry& registry, const ViewOptions& options = {});

/// The map near the target over a run, one snapshot per add(): each occupied voxel once, with the
/// snapshots at which it turned occupied or free, and each target cell unknown at the first
/// snapshot with the snapshot that first observed it. The page shows any snapshot from these.
class MapHistory {
 public:
  static constexpr int kNever = 1 << 30;
  MapHistory(const Box3d& target, double resolution);
  void add(const WorldModel& map);
  nlohmann::json json() const;

 private:
  Box3d target_, near_;
  double resolution_;
  int snapshots_ = 0;
  std::vector<Eigen::Vector3f> unknown_;
  std::vector<int> known_at_;
  std::unordered_map<std::uint64_t, std::size_t> index_;  // voxel key -> its entry
  std::vector<Eigen::Vector3f> centres_;
  std::vector<std::vector<int>> toggles_;
  std::vector<char> occupied_;
};

/// The page's data of a mission in flight, from its progress (RunOptions::on_progress).
class LiveRunData {
 public:
  LiveRunData(const MissionConfig& config, const ViewOptions& options = {});
  ~LiveRunData();
  nlohmann::json update(const MissionProgress& progress);

 private:
  ViewOptions options_;
  nlohmann::json world_;
  std::unique_ptr<MapHistory> history_;
};

struct ServeOptions {
  std::string bind = "127.0.0.1";  ///< the address to listen on; 0.0.0.0 for every interface
  int port = 8765;                 ///< 0: any free port
};

/// Serves the page on http://bind:port/ (cpp-httplib): `/` is the page with the newest data,
/// `/data?after=V` answers with the data once it is newer than version V (long poll, 204 after
/// 20 s). The page polls it and redraws in place. Stops in the destructor.
class PageServer {
 public:
  /// Throws IoError when it cannot listen (the port in use, an address not this machine's).
  explicit PageServer(const ServeOptions& options);
  ~PageServer();
  const std::string& url() const;
  /// Replaces the data (the page's `live.version` counts the calls; `done`: no more will come).
  void publish(nlohmann::json data, bool done);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::experiments
