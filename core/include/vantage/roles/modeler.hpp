#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vantage/capture.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

struct CloudRegistration {
  int index = 0;
  CaptureKind kind = CaptureKind::Main;
  double prior_error_m = 0.0;    ///< |t_estimated - t_true| of the camera
  double refined_error_m = 0.0;  ///< after registration
  double prior_error_rad = 0.0;
  double refined_error_rad = 0.0;
  bool converged = false;
};

struct ModelResult {
  enum class Status { Success, Failed };
  Status status = Status::Success;
  std::string message;
  std::vector<Eigen::Vector3f> points_world;  ///< the fused model
  std::vector<CloudRegistration> registrations;
  std::string model_file;  ///< written file, relative to the run directory
};

/// Builds a model of the object from the captured clouds (thesis §3.5, §7.1).
class Modeler : public Plugin {
 public:
  ~Modeler() override;
  /// Writes its model file(s) into `out_dir` atomically.
  virtual ModelResult build(const std::vector<Capture>& captures, const std::string& out_dir) = 0;
};

}  // namespace vantage
