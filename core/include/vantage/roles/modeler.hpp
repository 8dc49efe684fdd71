#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/capture.hpp"
#include "vantage/context.hpp"
#include "vantage/plugin.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/status.hpp"

namespace vantage {

/// How the modeller placed one cloud: the camera pose it settled on (the prior when it kept it).
struct CloudRegistration {
  int index = 0;  ///< into the captures handed to build()
  CaptureKind kind = CaptureKind::Main;
  Pose T_world_camera_refined = Pose::Identity();
  bool converged = false;  ///< a correction was accepted
};

struct ModelResult {
  ModelStatus status = ModelStatus::Success;
  std::string message;
  std::vector<Eigen::Vector3f> points_world;  ///< the fused model
  std::vector<CloudRegistration> registrations;
  std::string model_file;  ///< written file, relative to the run directory
  sim::Mesh mesh;          ///< a surface over the model, world frame (empty: the modeller built none)
  std::string mesh_file;   ///< its file, relative to the run directory ("" when none was written)
};

/// Builds a model of the object from the captured clouds (thesis §3.5, §7.1).
class Modeler : public Plugin {
 public:
  ~Modeler() override;
  virtual void configure(const PlanningContext& context) = 0;
  /// Writes its model file(s) into `out_dir` atomically ("" = write nothing).
  virtual ModelResult build(const std::vector<Capture>& captures, const std::string& out_dir) = 0;
};
template <>
struct RoleOf<Modeler> {
  static constexpr Role value = Role::Modeler;
};

}  // namespace vantage
