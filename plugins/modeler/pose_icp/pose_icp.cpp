// The thesis' future work (§7.1): register every cloud starting from the UAV's recorded pose,
// refine with ICP (or GICP) against the model built so far, fuse, voxel-filter, remove outliers.
#include <cmath>

#include <pcl/filters/crop_box.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include "vantage/context.hpp"
#include "vantage/io.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/version.hpp"

namespace vantage::modeler {

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& pts, const Eigen::Matrix4f& T) {
  Cloud::Ptr c(new Cloud);
  c->reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector4f q = T * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f);
    c->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  return c;
}

Cloud::Ptr voxel(const Cloud::Ptr& in, float leaf) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*out);
  return out;
}

Cloud::Ptr crop(const Cloud::Ptr& in, const Box3d& box) {
  Cloud::Ptr out(new Cloud);
  pcl::CropBox<pcl::PointXYZ> cb;
  cb.setInputCloud(in);
  cb.setMin(Eigen::Vector4f(float(box.min().x()), float(box.min().y()), float(box.min().z()), 1.f));
  cb.setMax(Eigen::Vector4f(float(box.max().x()), float(box.max().y()), float(box.max().z()), 1.f));
  cb.filter(*out);
  return out;
}

double rotationAngle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}
}  // namespace

class PoseIcp : public Modeler {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addString("method", "icp", "refinement: icp (point-to-point), gicp (generalized), none (pose prior only)")
        .oneOf({"icp", "gicp", "none"});
    s.addBool("use_help_clouds", true, "register and fuse the help clouds too (more overlap between views)");
    s.addDouble("crop_margin_m", 0.10, "clouds are cropped to the target volume grown by this").range(0, 10).withUnit("m");
    s.addDouble("registration_voxel_m", 0.005, "voxel size of the clouds ICP aligns").range(1e-4, 1).withUnit("m");
    s.addDouble("max_correspondence_m", 0.05, "ICP correspondence distance").range(1e-4, 10).withUnit("m");
    s.addInt("max_iterations", 60, "ICP iterations per cloud").range(1, 10000);
    s.addDouble("model_voxel_m", 0.003, "voxel size of the fused model").range(1e-4, 1).withUnit("m");
    s.addInt("outlier_neighbours", 16, "statistical outlier removal: neighbours (0 disables)").range(0, 1000);
    s.addDouble("outlier_stddev", 2.0, "statistical outlier removal: std-dev multiplier").range(0.1, 100);
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    ctx_ = &ctx;
    method_ = p.getString("method");
    use_help_ = p.getBool("use_help_clouds");
    margin_ = p.getDouble("crop_margin_m");
    reg_voxel_ = float(p.getDouble("registration_voxel_m"));
    max_corr_ = p.getDouble("max_correspondence_m");
    max_iter_ = int(p.getInt("max_iterations"));
    model_voxel_ = float(p.getDouble("model_voxel_m"));
    outlier_k_ = int(p.getInt("outlier_neighbours"));
    outlier_std_ = p.getDouble("outlier_stddev");
  }

  ModelResult build(const std::vector<Capture>& captures, const std::string& out_dir) override {
    ModelResult res;
    Box3d region = ctx_->target.box();
    region.extend(region.min() - Eigen::Vector3d::Constant(margin_));
    region.extend(region.max() + Eigen::Vector3d::Constant(margin_));
    Cloud::Ptr model(new Cloud), model_ds(new Cloud);
    // The first cloud anchors the model's frame; errors are measured in that frame, so that a
    // model consistent up to the anchor's own pose error counts as registered.
    bool anchored = false;
    Pose anchor_correction = Pose::Identity();  // true_0 * refined_0^-1
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const Capture& c = captures[i];
      if (c.kind == CaptureKind::Help && !use_help_) continue;
      const Eigen::Matrix4f prior = c.T_world_camera_estimated.matrix().cast<float>();
      Cloud::Ptr cloud = crop(toPcl(c.points_camera, prior), region);
      Cloud::Ptr ds = voxel(cloud, reg_voxel_);
      Eigen::Matrix4f correction = Eigen::Matrix4f::Identity();
      bool converged = !anchored;
      if (anchored && method_ != "none" && ds->size() >= 30 && model_ds->size() >= 30) {
        Cloud aligned;
        if (method_ == "gicp") {
          pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
          setup(icp, ds, model_ds);
          icp.align(aligned);
          converged = icp.hasConverged();
          if (converged) correction = icp.getFinalTransformation();
        } else {
          pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
          setup(icp, ds, model_ds);
          icp.align(aligned);
          converged = icp.hasConverged();
          if (converged) correction = icp.getFinalTransformation();
        }
      }
      Pose refined(Eigen::Matrix4d(correction.cast<double>() * c.T_world_camera_estimated.matrix()));
      if (!anchored) {
        anchor_correction = c.T_world_camera_true * refined.inverse();
        anchored = true;
      }
      CloudRegistration reg;
      reg.index = int(i);
      reg.kind = c.kind;
      reg.converged = converged;
      const Pose prior_in_truth = anchor_correction * c.T_world_camera_estimated;
      const Pose refined_in_truth = anchor_correction * refined;
      reg.prior_error_m = (prior_in_truth.translation() - c.T_world_camera_true.translation()).norm();
      reg.refined_error_m = (refined_in_truth.translation() - c.T_world_camera_true.translation()).norm();
      reg.prior_error_rad = rotationAngle(prior_in_truth.linear().transpose() * c.T_world_camera_true.linear());
      reg.refined_error_rad = rotationAngle(refined_in_truth.linear().transpose() * c.T_world_camera_true.linear());
      res.registrations.push_back(reg);
      Cloud moved;
      pcl::transformPointCloud(*cloud, moved, correction);
      *model += moved;
      model_ds = voxel(model, reg_voxel_);
    }
    if (model->empty()) {
      res.status = ModelResult::Status::Failed;
      res.message = "no captured point lies near the target";
      return res;
    }
    Cloud::Ptr fused = crop(voxel(model, model_voxel_), ctx_->target.box());
    if (outlier_k_ > 0 && int(fused->size()) > outlier_k_) {
      Cloud::Ptr clean(new Cloud);
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
      sor.setInputCloud(fused);
      sor.setMeanK(outlier_k_);
      sor.setStddevMulThresh(outlier_std_);
      sor.filter(*clean);
      fused = clean;
    }
    res.points_world.reserve(fused->size());
    for (const auto& p : *fused) res.points_world.emplace_back(p.x, p.y, p.z);
    if (!out_dir.empty()) {
      writePly(out_dir + "/model.ply", res.points_world);
      res.model_file = "model.ply";
    }
    return res;
  }

 private:
  template <class Icp>
  void setup(Icp& icp, const Cloud::Ptr& source, const Cloud::Ptr& target) const {
    icp.setInputSource(source);
    icp.setInputTarget(target);
    icp.setMaxCorrespondenceDistance(max_corr_);
    icp.setMaximumIterations(max_iter_);
    icp.setTransformationEpsilon(1e-8);
    icp.setEuclideanFitnessEpsilon(1e-8);
  }

  MissionContext* ctx_ = nullptr;
  std::string method_ = "icp";
  bool use_help_ = true;
  double margin_ = 0.1, max_corr_ = 0.05, outlier_std_ = 2.0;
  float reg_voxel_ = 0.005f, model_voxel_ = 0.003f;
  int max_iter_ = 60, outlier_k_ = 16;
};

}  // namespace vantage::modeler

VANTAGE_EXPORT_MODELER(pose_icp, vantage::modeler::PoseIcp,
                       "register clouds from the UAV's pose, refine with ICP/GICP, fuse and filter; writes model.ply")
