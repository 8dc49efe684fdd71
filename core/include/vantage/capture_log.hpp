#pragma once
// A run's captures on disk: clouds/NNN_<kind>.pcd (points in the camera optical frame) and
// clouds/poses.csv (one row per cloud: kind, iteration, stamp, the estimated camera pose, the
// true one where a simulator knew it, the commanded view). The replay executor reads it back.
#include <optional>
#include <string>
#include <vector>

#include "vantage/capture.hpp"

namespace vantage {

struct RecordedCapture {
  Capture capture;
  std::optional<Pose> T_world_camera_true;
  std::string file;  ///< the PCD, relative to clouds/
};

/// Writes `dir`/clouds/ (atomically per file). `true_poses` is empty or one per capture.
void writeCaptureLog(const std::string& dir, const std::vector<Capture>& captures,
                     const std::vector<std::optional<Pose>>& true_poses);
/// Reads `run_dir`/clouds/; throws IoError naming the file (and line) on a missing or broken one.
std::vector<RecordedCapture> readCaptureLog(const std::string& run_dir);

}  // namespace vantage
