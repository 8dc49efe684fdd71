// The UAV as a sphere, cylinder or box against an fcl::OcTree built from the map (rebuilt when
// the map changes). Unknown space is free, or occupied by a parameter (then every never-observed
// cell within the body's bounding box collides). Segments are checked continuously — the swept
// volume of the body's bounding sphere, a capsule, exact for a sphere and conservative otherwise —
// or by sampling at a resolution.
#include <cmath>
#include <limits>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include "vantage/context.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/world_model.hpp"

namespace vantage::collision_checker {

class Fcl : public CollisionChecker {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addString("shape", "sphere", "the UAV's collision body").oneOf({"sphere", "cylinder", "box"});
    s.addDouble("radius_m", -1.0, "sphere or cylinder radius; < 0: uav.radius_m").withUnit("m");
    s.addDouble("height_m", 0.15, "cylinder height (vertical axis)").range(1e-3, 10).withUnit("m");
    s.addVector3("box_size_m", {0.5, 0.5, 0.15}, "box edges x, y, z (axis-aligned: checks get positions only)")
        .withUnit("m");
    s.addBool("unknown_is_occupied", false, "never-observed cells inside the body's bounding box collide");
    s.addDouble("occupied_threshold", 0.5, "cells with P above this are obstacles").range(0.5, 1.0);
    s.addString("segment_check", "continuous", "continuous (swept bounding sphere) or discrete (sampled)")
        .oneOf({"continuous", "discrete"});
    s.addDouble("segment_step_m", 0.0, "discrete sampling step; 0 = the map resolution").atLeast(0).withUnit("m");
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    ctx_ = &ctx;
    const std::string shape = p.getString("shape");
    const double r = p.getDouble("radius_m") < 0 ? ctx.uav.radius_m : p.getDouble("radius_m");
    if (shape == "sphere") {
      body_ = std::make_shared<fcl::Sphered>(r);
      bounding_radius_ = r;
      half_extent_ = Eigen::Vector3d::Constant(r);
    } else if (shape == "cylinder") {
      const double h = p.getDouble("height_m");
      body_ = std::make_shared<fcl::Cylinderd>(r, h);
      bounding_radius_ = std::hypot(r, h / 2);
      half_extent_ = Eigen::Vector3d(r, r, h / 2);
    } else {
      const Eigen::Vector3d b = p.getVector3("box_size_m");
      body_ = std::make_shared<fcl::Boxd>(b.x(), b.y(), b.z());
      bounding_radius_ = 0.5 * b.norm();
      half_extent_ = Eigen::Vector3d(0.5 * b.head<2>().norm(), 0.5 * b.head<2>().norm(), b.z() / 2);  // any yaw
    }
    unknown_blocks_ = p.getBool("unknown_is_occupied");
    threshold_ = p.getDouble("occupied_threshold");
    continuous_ = p.getString("segment_check") == "continuous";
    step_ = p.getDouble("segment_step_m") > 0 ? p.getDouble("segment_step_m") : ctx.map->resolution();
    revision_ = std::numeric_limits<std::uint64_t>::max();
  }

  bool isFree(const Eigen::Vector3d& p) override { return isFree(p, 0.0); }

  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) override {
    if (!isFree(a) || !isFree(b)) return false;
    const double len = (b - a).norm();
    if (len < 1e-9) return true;
    if (continuous_) {
      for (int i = 0; i <= 16; ++i)  // the end points above; the swept capsule must stay in the workspace
        if (!ctx_->workspace.contains(a + (b - a) * (i / 16.0))) return false;
      refresh();
      if (tree_obj_) {
        auto capsule = std::make_shared<fcl::Capsuled>(bounding_radius_, len);
        fcl::Transform3d tf = fcl::Transform3d::Identity();
        tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a) / len).toRotationMatrix();
        tf.translation() = 0.5 * (a + b);
        fcl::CollisionObjectd swept(capsule, tf);
        if (collides(swept)) return false;
      }
      if (unknown_blocks_) {
        const int n = std::max(1, int(std::ceil(len / ctx_->map->resolution())));
        for (int i = 0; i <= n; ++i)
          if (touchesUnknown(a + (b - a) * (double(i) / n))) return false;
      }
      return true;
    }
    const int n = std::max(1, int(std::ceil(len / step_)));
    for (int i = 1; i < n; ++i)
      if (!isFree(a + (b - a) * (double(i) / n))) return false;
    return true;
  }

 private:
  bool isFree(const Eigen::Vector3d& p, double yaw) {
    if (!ctx_->workspace.contains(p)) return false;
    refresh();
    if (tree_obj_) {
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      tf.translation() = p;
      fcl::CollisionObjectd body(body_, tf);
      if (collides(body)) return false;
    }
    return !(unknown_blocks_ && touchesUnknown(p));
  }

  bool collides(const fcl::CollisionObjectd& obj) const {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&obj, tree_obj_.get(), request, result);
    return result.isCollision();
  }

  bool touchesUnknown(const Eigen::Vector3d& p) const {
    const double res = ctx_->map->resolution();
    const Eigen::Vector3d lo = p - half_extent_, hi = p + half_extent_;
    for (double z = lo.z(); z <= hi.z() + 1e-9; z += res)
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += res)
        for (double x = lo.x(); x <= hi.x() + 1e-9; x += res)
          if (!ctx_->map->isObserved({x, y, z})) return true;
    return false;
  }

  // fcl::OcTree keeps a shared pointer to a snapshot of the map, rebuilt per map revision.
  void refresh() {
    if (revision_ == ctx_->map->revision()) return;
    revision_ = ctx_->map->revision();
    tree_obj_.reset();
    if (ctx_->map->octree().size() == 0) return;
    auto copy = std::make_shared<octomap::OcTree>(ctx_->map->octree());
    copy->setOccupancyThres(threshold_);
    auto geometry = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(copy));
    geometry->setOccupancyThres(threshold_);
    geometry->setFreeThres(threshold_);  // binary: a cell is an obstacle or free, never "uncertain"
    tree_obj_ = std::make_unique<fcl::CollisionObjectd>(geometry, fcl::Transform3d::Identity());
  }

  MissionContext* ctx_ = nullptr;
  std::shared_ptr<fcl::CollisionGeometryd> body_;
  double bounding_radius_ = 0.2, threshold_ = 0.5, step_ = 0.025;
  Eigen::Vector3d half_extent_ = Eigen::Vector3d::Constant(0.2);
  bool unknown_blocks_ = false, continuous_ = true;
  std::uint64_t revision_ = 0;
  std::unique_ptr<fcl::CollisionObjectd> tree_obj_;
};

}  // namespace vantage::collision_checker

VANTAGE_EXPORT_COLLISION_CHECKER(fcl, vantage::collision_checker::Fcl,
                                 "FCL: a sphere, cylinder or box UAV against an fcl::OcTree of the map")
