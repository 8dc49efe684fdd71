// The UAV as a sphere, cylinder or box against an fcl::OcTree built from the map (rebuilt when
// the map changes). Unknown space is free, or occupied by a parameter (then every never-observed
// cell within the body's bounding box collides). Segments are checked continuously — the swept
// volume of the body's bounding sphere, a capsule, exact for a sphere and conservative otherwise —
// or by sampling at a resolution.
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "vantage/context.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/world_model.hpp"

namespace vantage::collision_checker {

class Fcl : public CollisionChecker {
 public:
  static void declareParameters(ParamBinder<Fcl>& p) {
    p.add("shape", &Fcl::shape_, "the UAV's collision body").oneOf({"sphere", "cylinder", "box"});
    p.add("radius_m", &Fcl::radius_param_, "sphere or cylinder radius; < 0: uav.radius_m").withUnit("m");
    p.add("height_m", &Fcl::height_m_, "cylinder height (vertical axis)").range(1e-3, 10).withUnit("m");
    p.add("box_size_m", &Fcl::box_size_m_, "box edges x, y, z (axis-aligned: checks get positions only)").withUnit("m");
    p.add("unknown_is_occupied", &Fcl::unknown_blocks_, "never-observed cells inside the body's bounding box collide");
    p.add("occupied_threshold", &Fcl::threshold_, "cells with P above this are obstacles").range(0.5, 1.0);
    p.choice("segment_check", &Fcl::continuous_, {{"continuous", true}, {"discrete", false}},
             "continuous (swept bounding sphere) or discrete (sampled)");
    p.add("segment_step_m", &Fcl::step_param_, "discrete sampling step; 0 = the map resolution")
        .atLeast(0)
        .withUnit("m");
    p.require(
        "box_size_m > 0 on every axis", [](const Fcl& f) { return (f.box_size_m_.array() > 0).all(); },
        &Fcl::box_size_m_);
  }
  void configure(const PlanningContext& ctx) override {
    ctx_ = &ctx;
    const double r = radius_param_ < 0 ? ctx.uav().radius_m : radius_param_;
    if (shape_ == "sphere") {
      body_ = std::make_shared<fcl::Sphered>(r);
      bounding_radius_ = r;
      half_extent_ = Eigen::Vector3d::Constant(r);
    } else if (shape_ == "cylinder") {
      body_ = std::make_shared<fcl::Cylinderd>(r, height_m_);
      bounding_radius_ = std::hypot(r, height_m_ / 2);
      half_extent_ = Eigen::Vector3d(r, r, height_m_ / 2);
    } else {
      const Eigen::Vector3d& b = box_size_m_;
      body_ = std::make_shared<fcl::Boxd>(b.x(), b.y(), b.z());
      bounding_radius_ = 0.5 * b.norm();
      half_extent_ = Eigen::Vector3d(0.5 * b.head<2>().norm(), 0.5 * b.head<2>().norm(), b.z() / 2);  // any yaw
    }
    step_ = step_param_ > 0 ? step_param_ : ctx.map().resolution();
  }

  bool isFree(const Eigen::Vector3d& p) const override { return isFree(p, 0.0); }

  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    if (!isFree(a) || !isFree(b)) return false;
    const double len = (b - a).norm();
    if (len < 1e-9) return true;
    if (continuous_) {
      for (int i = 0; i <= 16; ++i)  // the end points above; the swept capsule must stay in the workspace
        if (!ctx_->workspace().contains(a + (b - a) * (i / 16.0))) return false;
      const auto tree = refresh();
      if (tree) {
        auto capsule = std::make_shared<fcl::Capsuled>(bounding_radius_, len);
        fcl::Transform3d tf = fcl::Transform3d::Identity();
        tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a) / len).toRotationMatrix();
        tf.translation() = 0.5 * (a + b);
        fcl::CollisionObjectd swept(capsule, tf);
        if (collides(swept, *tree)) return false;
      }
      if (unknown_blocks_) {
        const int n = std::max(1, int(std::ceil(len / ctx_->map().resolution())));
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
  bool isFree(const Eigen::Vector3d& p, double yaw) const {
    if (!ctx_->workspace().contains(p)) return false;
    const auto tree = refresh();
    if (tree) {
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      tf.translation() = p;
      fcl::CollisionObjectd body(body_, tf);
      if (collides(body, *tree)) return false;
    }
    return !(unknown_blocks_ && touchesUnknown(p));
  }

  static bool collides(const fcl::CollisionObjectd& obj, const fcl::CollisionObjectd& tree) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&obj, &tree, request, result);
    return result.isCollision();
  }

  bool touchesUnknown(const Eigen::Vector3d& p) const {
    const double res = ctx_->map().resolution();
    const Eigen::Vector3d lo = p - half_extent_, hi = p + half_extent_;
    for (double z = lo.z(); z <= hi.z() + 1e-9; z += res)
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += res)
        for (double x = lo.x(); x <= hi.x() + 1e-9; x += res)
          if (!ctx_->map().isObserved({x, y, z})) return true;
    return false;
  }

  // fcl::OcTree keeps a shared pointer to a snapshot of the map, rebuilt per map revision under
  // the lock; a query holds its own reference, so a rebuild never pulls the tree from under it.
  std::shared_ptr<const fcl::CollisionObjectd> refresh() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (built_ == ctx_->map().revision() + 1) return tree_obj_;
    built_ = ctx_->map().revision() + 1;
    tree_obj_.reset();
    if (ctx_->map().octree().size() == 0) return tree_obj_;
    auto copy = std::make_shared<octomap::OcTree>(ctx_->map().octree());
    copy->setOccupancyThres(threshold_);
    auto geometry = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(copy));
    geometry->setOccupancyThres(threshold_);
    geometry->setFreeThres(threshold_);  // binary: a cell is an obstacle or free, never "uncertain"
    tree_obj_ = std::make_shared<fcl::CollisionObjectd>(geometry, fcl::Transform3d::Identity());
    return tree_obj_;
  }

  const PlanningContext* ctx_ = nullptr;
  std::string shape_ = "sphere";
  double radius_param_ = -1.0, height_m_ = 0.15, step_param_ = 0.0;
  Eigen::Vector3d box_size_m_{0.5, 0.5, 0.15};
  std::shared_ptr<fcl::CollisionGeometryd> body_;
  double bounding_radius_ = 0.2, threshold_ = 0.5, step_ = 0.025;
  Eigen::Vector3d half_extent_ = Eigen::Vector3d::Constant(0.2);
  bool unknown_blocks_ = false, continuous_ = true;
  mutable std::mutex mutex_;
  mutable std::uint64_t built_ = 0;  // map revision + 1 of tree_obj_ (0: none yet)
  mutable std::shared_ptr<const fcl::CollisionObjectd> tree_obj_;
};

}  // namespace vantage::collision_checker

VANTAGE_EXPORT_COLLISION_CHECKER(fcl, vantage::collision_checker::Fcl,
                                 "FCL: a sphere, cylinder or box UAV against an fcl::OcTree of the map")
