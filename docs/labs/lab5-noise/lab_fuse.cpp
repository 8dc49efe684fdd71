// Lab 5: a modeller. Place every main cloud where the UAV believed it was, keep what lies near
// the target, and fuse the clouds on a voxel grid. Read README.md first.
// Build, then grade: vantage lab check 5 --dir build
#include <map>
#include <tuple>

#include "vantage/context.hpp"
#include "vantage/io.hpp"
#include "vantage/roles/modeler.hpp"

namespace vantage::modeler {

class LabFuse : public Modeler {
 public:
  static void declareParameters(ParamBinder<LabFuse>& p) {
    p.add("voxel_m", &LabFuse::voxel_, "edge of the fusion voxels: one model point per voxel")
        .range(1e-4, 1)
        .withUnit("m");
    p.add("crop_margin_m", &LabFuse::margin_, "keep points within the target volume grown by this")
        .range(0, 10)
        .withUnit("m");
    p.add("use_help_clouds", &LabFuse::use_help_, "fuse the help clouds too (by default only the main ones)");
  }
  void configure(const PlanningContext& context) override { target_ = context.target().box(); }

  ModelResult build(const std::vector<Capture>& captures, const std::string& out_dir) override {
    ModelResult res;
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const Capture& c = captures[i];
      // TODO(lab 5), step 1: skip help clouds unless use_help_; for the others, record how the
      //   cloud was placed: a CloudRegistration {index i, c.kind, the pose it was placed with
      //   (the UAV's estimate, c.T_world_camera_estimated), converged = false (nothing refined)}.
      // TODO(lab 5), step 2: each point to the world frame (toWorld, or T * p), kept when it lies
      //   in target_ grown by margin_ on every side.
      // TODO(lab 5), step 3: fuse: one point per voxel of edge voxel_ (floor(p / voxel_) on each
      //   axis), the mean of the points that fell in it, into res.points_world.
      (void)c;
    }
    if (!out_dir.empty()) {
      writePly(out_dir + "/model.ply", res.points_world);
      res.model_file = "model.ply";
    }
    return res;
  }

 private:
  Box3d target_;
  double voxel_ = 0.003, margin_ = 0.05;
  bool use_help_ = false;
};

}  // namespace vantage::modeler

VANTAGE_EXPORT_MODELER(lab_fuse, vantage::modeler::LabFuse,
                       "lab 5: clouds at the UAV's estimated poses, cropped to the target, fused on a voxel grid")
