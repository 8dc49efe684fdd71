// Lab 5, the instructors' solution (graded in CI by labs.Lab5StarterFailsSolutionPasses).
#include <cmath>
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
    struct Sum {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();  // Eigen leaves a default-constructed vector unset
      int n = 0;
    };
    std::map<std::tuple<long, long, long>, Sum> cells;
    const Box3d keep((target_.min().array() - margin_).matrix(), (target_.max().array() + margin_).matrix());
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const Capture& c = captures[i];
      if (c.kind == CaptureKind::Help && !use_help_) continue;
      res.registrations.push_back({int(i), c.kind, c.T_world_camera_estimated, false});
      for (const Eigen::Vector3f& p : toWorld(c.points_camera, c.T_world_camera_estimated)) {
        const Eigen::Vector3d q = p.cast<double>();
        if (!keep.contains(q)) continue;
        auto& cell = cells[{long(std::floor(q.x() / voxel_)), long(std::floor(q.y() / voxel_)),
                            long(std::floor(q.z() / voxel_))}];
        cell.p += q;
        ++cell.n;
      }
    }
    for (const auto& [key, cell] : cells) res.points_world.push_back((cell.p / cell.n).cast<float>());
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
