#pragma once
// `vantage view RUN_DIR`: one self-contained HTML page of a run (docs/viewer.md) — the scene's
// ground truth, the final map, every evaluated view coloured by its Table 5.1 bucket, the flown
// path and captures, the model cloud, an iteration slider and the summary's figures. three.js
// and the data are inlined; the page opens from disk with no network and no server.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace vantage {
class PluginRegistry;
}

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

}  // namespace vantage::experiments
