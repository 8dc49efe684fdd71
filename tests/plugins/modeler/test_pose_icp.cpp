#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include "test_support.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;

namespace {
// Main clouds from `count` views on a circle around the validation cylinder.
struct Circle {
  std::vector<Capture> captures;
  std::vector<Pose> truth;
};
Circle captureCircle(Executor& ex, int count) {
  Circle c;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * kPi * i / count;
    const View v({0.54 * std::cos(a), 0.54 * std::sin(a), 1.31}, a + kPi, deg2rad(30.5));
    auto r = ex.execute({v}, i);
    c.captures.push_back(r.captures.back());
    c.truth.push_back(r.true_poses.back());
  }
  return c;
}

// Mean camera pose error over the clouds, of the refined poses or of the pose priors: the
// position error in metres, or with `degrees` the rotation angle.
double mean(const ModelResult& m, const Circle& c, bool refined, bool degrees = false) {
  double s = 0;
  for (const auto& r : m.registrations) {
    const std::size_t k = std::size_t(r.index);
    const Pose& T = refined ? r.T_world_camera_refined : c.captures[k].T_world_camera_estimated;
    if (degrees) {
      const Eigen::Matrix3d d = T.linear().transpose() * c.truth[k].linear();
      s += rad2deg(std::acos(std::clamp((d.trace() - 1.0) / 2.0, -1.0, 1.0)));
    } else {
      s += (T.translation() - c.truth[k].translation()).norm();
    }
  }
  return s / double(m.registrations.size());
}

struct CylinderWorld {
  WorldModel map;
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  PlanningContext ctx;
  CylinderWorld() : ctx(makeContext(map)) {}
  static PlanningContext makeContext(const WorldModel& map) {
    test::ContextSpec spec;
    spec.uav.start = View({0.6, 0, 1.3}, kPi, deg2rad(30.5));
    return spec.make(map);
  }
};
}  // namespace

// Clouds captured around the validation cylinder under centimetre-level positioning noise: ICP
// refinement must lower the pose error below the prior's.
TEST(PoseIcp, LowersTheRegistrationErrorBelowThePosePrior) {
  CylinderWorld s;
  auto ex = test::makeExecutor(s.ctx, "sim_uav", &s.scene,
                               "{positioning: custom, position_sigma_m: 0.01, yaw_sigma_deg: 0.5, "
                               "help_clouds: false, pixel_step: 2}");
  const Circle c = captureCircle(*ex, 12);
  const std::string dir = test::tempDir("model");
  auto gicp = test::makeModeler(s.ctx, "pose_icp");
  const ModelResult m = gicp->build(c.captures, dir);
  ASSERT_EQ(m.status, ModelStatus::Success) << m.message;
  ASSERT_EQ(m.registrations.size(), 12u);
  const double prior = mean(m, c, false), refined = mean(m, c, true);
  EXPECT_GT(prior, 0.008);  // E|e| for 1 cm per axis is 1.6 cm
  EXPECT_LT(refined, 0.7 * prior) << "prior " << prior << " refined " << refined;
  EXPECT_TRUE(std::filesystem::exists(dir + "/model.ply"));
  EXPECT_GT(m.points_world.size(), 1000u);
  for (const auto& p : m.points_world) ASSERT_TRUE(s.ctx.target().contains(p.cast<double>()));
  // The prior alone keeps the errors as they were.
  auto none = test::makeModeler(s.ctx, "pose_icp", "{method: none}");
  const ModelResult n = none->build(c.captures, "");
  EXPECT_NEAR(mean(n, c, true), mean(n, c, false), 1e-3);
}

// Under motion-capture-like priors (1 mm, 0.1 deg) the priors are about as good as registration
// can be on 5 mm voxels. Told the error model, the modeller weighs its matches against it and
// must not make the poses worse; blind to it (the executor's model unknown), it assumes GPS-like
// priors, and on the symmetric cylinder the clouds turn about its axis as far as those allow.
// Measured: prior 1.44 mm / 0.049 deg; told 0.48 mm / 0.040 deg; blind 0.95 mm / 0.097 deg.
TEST(PoseIcp, DoesNotWorsenMotionCapturePosesWhenToldTheirErrorModel) {
  CylinderWorld s;
  auto ex = test::makeExecutor(s.ctx, "sim_uav", &s.scene, "{positioning: mocap, help_clouds: false, pixel_step: 2}");
  const Circle c = captureCircle(*ex, 8);
  const ModelResult blind = test::makeModeler(s.ctx, "pose_icp")->build(c.captures, "");
  s.ctx.setPoseErrorModel(ex->poseErrorModel());
  ASSERT_NEAR(s.ctx.poseErrorModel().position_sigma_m, 0.001, 1e-12);
  const ModelResult m = test::makeModeler(s.ctx, "pose_icp")->build(c.captures, "");
  ASSERT_EQ(m.status, ModelStatus::Success) << m.message;
  EXPECT_LT(mean(m, c, false), 0.003);
  EXPECT_LE(mean(m, c, true), 1.05 * mean(m, c, false));
  EXPECT_LE(mean(m, c, true, true), 1.05 * mean(m, c, false, true));
  EXPECT_GT(mean(blind, c, true, true), mean(m, c, true, true))
      << "the error model is what keeps ICP from spinning the cylinder";
}

// The validation cylinder (radius 0.1 m, z from 0.9 to 1.1 m) from 12 views at exact poses: the
// surface mesh is closed, its side lies on the cylinder and its top on the top cap within a
// millimetre or two, model_mesh.ply holds it, and mesh: none builds none.
TEST(PoseIcp, TheSurfaceMeshIsClosedAndLiesOnTheCylinder) {
  CylinderWorld s;
  auto ex = test::makeExecutor(s.ctx, "sim_uav", &s.scene, "{positioning: none, help_clouds: false, pixel_step: 2}");
  const Circle c = captureCircle(*ex, 12);
  const std::string dir = test::tempDir("mesh");
  const ModelResult m = test::makeModeler(s.ctx, "pose_icp")->build(c.captures, dir);
  ASSERT_EQ(m.status, ModelStatus::Success) << m.message;
  ASSERT_GT(m.mesh.triangles.size(), 1000u);
  EXPECT_TRUE(isClosedSurface(m.mesh));
  EXPECT_EQ(m.mesh_file, "model_mesh.ply");
  EXPECT_TRUE(std::filesystem::exists(dir + "/model_mesh.ply"));
  std::vector<double> side, top;
  for (const Eigen::Vector3f& v : m.mesh.vertices) {
    const double r = std::hypot(double(v.x()), double(v.y()));
    if (v.z() > 0.93f && v.z() < 1.07f) side.push_back(std::abs(r - 0.1));  // 3 cm or more from a cap
    if (v.z() > 1.0f && r < 0.08) top.push_back(std::abs(double(v.z()) - 1.1));
  }
  ASSERT_GT(side.size(), 1000u);
  ASSERT_GT(top.size(), 200u);
  const auto quantile = [](std::vector<double> e, double q) {
    std::sort(e.begin(), e.end());
    return e[std::size_t(q * double(e.size() - 1))];
  };
  EXPECT_LT(quantile(side, 0.5), 0.001);
  EXPECT_LT(quantile(side, 0.95), 0.003);
  EXPECT_LT(quantile(top, 0.5), 0.001);
  EXPECT_LT(quantile(top, 0.95), 0.003);

  const std::string none_dir = test::tempDir("mesh_none");
  const ModelResult none = test::makeModeler(s.ctx, "pose_icp", "{mesh: none}")->build(c.captures, none_dir);
  EXPECT_TRUE(none.mesh.triangles.empty());
  EXPECT_FALSE(std::filesystem::exists(none_dir + "/model_mesh.ply"));
  EXPECT_EQ(none.points_world.size(), m.points_world.size()) << "the mesh leaves the cloud as it was";
}

// 200 stray points inside the target volume, each at least 4 cm off every surface and far from
// the others, added to a clean cloud: without the statistical outlier filter the model keeps all
// 200 (one per 3 mm voxel), with it none, and the surface points stay.
TEST(PoseIcp, TheOutlierFilterRemovesStrayPointsAndKeepsTheSurface) {
  CylinderWorld s;
  auto ex = test::makeExecutor(s.ctx, "sim_uav", &s.scene,
                               "{positioning: custom, position_sigma_m: 0.0, yaw_sigma_deg: 0.0, "
                               "help_clouds: false, depth_noise: false, pixel_step: 2}");
  Circle c = captureCircle(*ex, 1);
  Capture& cap = c.captures[0];
  const Box3d box = s.ctx.target().box();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3f> strays;
  while (strays.size() < 200) {
    const Eigen::Vector3d w = box.min() + (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3f p = w.cast<float>();
    if (s.scene.distanceToSurface(p, 0.1) < 0.04) continue;
    if (std::any_of(strays.begin(), strays.end(), [&](const Eigen::Vector3f& q) { return (q - p).norm() < 0.03f; }))
      continue;
    strays.push_back(p);
    cap.points_camera.push_back((cap.T_world_camera_estimated.inverse() * w).cast<float>());
  }
  auto offSurface = [&](const ModelResult& m) {
    std::size_t off = 0, on = 0;
    for (const auto& p : m.points_world) (s.scene.distanceToSurface(p, 0.1) > 0.01 ? off : on) += 1;
    return std::pair<std::size_t, std::size_t>{off, on};
  };
  const ModelResult raw =
      test::makeModeler(s.ctx, "pose_icp", "{method: none, outlier_neighbours: 0}")->build(c.captures, "");
  const ModelResult clean = test::makeModeler(s.ctx, "pose_icp", "{method: none}")->build(c.captures, "");
  ASSERT_EQ(raw.status, ModelStatus::Success) << raw.message;
  ASSERT_EQ(clean.status, ModelStatus::Success) << clean.message;
  const auto [raw_off, raw_on] = offSurface(raw);
  const auto [clean_off, clean_on] = offSurface(clean);
  EXPECT_EQ(raw_off, 200u);
  EXPECT_EQ(clean_off, 0u);
  EXPECT_GT(raw_on, 1000u);
  EXPECT_GE(double(clean_on), 0.97 * double(raw_on));
}

namespace {
// Mean error of the relative pose between consecutive clouds (their translation, in metres):
// what registration can correct, whatever error the whole model shares.
double relativeError(const ModelResult& m, const Circle& c, bool refined) {
  double s = 0;
  const std::size_t n = m.registrations.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = m.registrations[k];
    const auto& b = m.registrations[(k + 1) % n];
    const Pose& Ta = refined ? a.T_world_camera_refined : c.captures[std::size_t(a.index)].T_world_camera_estimated;
    const Pose& Tb = refined ? b.T_world_camera_refined : c.captures[std::size_t(b.index)].T_world_camera_estimated;
    const Pose est = Ta.inverse() * Tb;
    const Pose truth = c.truth[std::size_t(a.index)].inverse() * c.truth[std::size_t(b.index)];
    s += (est.translation() - truth.translation()).norm();
  }
  return s / double(n);
}
}  // namespace

// GPS-like priors (3 cm, 1 deg) on 12 views around the cylinder, the error model known: the joint
// registration makes the clouds consistent with each other (the relative poses of neighbours
// several times closer to the truth than the priors') and puts the model where the priors put it
// on average, not where one of them does. What it cannot observe, each cloud's turn about the
// cylinder's axis, stays at the priors' word. Measured: relative error prior 65.5 mm, joint
// 8.4 mm (sequential 7.0 mm); absolute prior 49.4 mm, joint 9.1 mm.
TEST(PoseIcp, JointRegistrationMakesGpsLikeCloudsConsistent) {
  CylinderWorld s;
  auto ex = test::makeExecutor(s.ctx, "sim_uav", &s.scene, "{positioning: gps, help_clouds: false, pixel_step: 2}");
  const Circle c = captureCircle(*ex, 12);
  s.ctx.setPoseErrorModel(ex->poseErrorModel());
  const ModelResult joint = test::makeModeler(s.ctx, "pose_icp")->build(c.captures, "");
  ASSERT_EQ(joint.status, ModelStatus::Success) << joint.message;
  ASSERT_EQ(joint.registrations.size(), 12u);
  for (const auto& r : joint.registrations) EXPECT_TRUE(r.converged) << "cloud " << r.index << " matched no other";
  const double prior_rel = relativeError(joint, c, false), joint_rel = relativeError(joint, c, true);
  EXPECT_GT(prior_rel, 0.03);
  EXPECT_LT(joint_rel, 0.2 * prior_rel) << "prior " << prior_rel << " joint " << joint_rel;
  EXPECT_LT(mean(joint, c, true), 0.3 * mean(joint, c, false))
      << "prior " << mean(joint, c, false) << " joint " << mean(joint, c, true);
}

// The cage of the thesis' flights with the cereal box on its podium; its floor, walls and podium
// are the known environment (map.prior: environment). Twelve GPS-like clouds on a circle: matched
// to each other they agree, but the model lies where their priors put it on average; matched to
// the podium and walls as well, it lies where they are (measured: priors 57.5 mm / 0.84 deg,
// clouds alone 32.9 mm / 0.31 deg, with the environment 2.8 mm / 0.04 deg).
TEST(PoseIcp, TheKnownEnvironmentPutsTheModelWhereItIs) {
  WorldModel map;
  const sim::Scene scene = sim::makeBuiltinScene("cage", "cereal");
  test::ContextSpec spec;
  spec.target = TargetVolume(scene.target, 1.5, TargetVolume::Shape::Cube);
  spec.workspace = scene.workspace;
  spec.uav.start = View({0.6, 0, 1.16}, kPi, deg2rad(30.5));
  PlanningContext ctx = spec.make(map);
  sim::Mesh environment;
  for (const auto& o : scene.objects())
    if (!o.is_target) environment.append(o.mesh);
  auto ex = test::makeExecutor(ctx, "sim_uav", &scene, "{positioning: gps, help_clouds: false, pixel_step: 2}");
  Circle c;
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * kPi * i / 12;
    auto r = ex->execute({View({0.6 * std::cos(a), 0.6 * std::sin(a), 1.16}, a + kPi, deg2rad(30.5))}, i);
    c.captures.push_back(r.captures.back());
    c.truth.push_back(r.true_poses.back());
  }
  ctx.setPoseErrorModel(ex->poseErrorModel());
  const ModelResult blind = test::makeModeler(ctx, "pose_icp")->build(c.captures, "");
  ctx.setEnvironment(&environment);
  const ModelResult anchored = test::makeModeler(ctx, "pose_icp")->build(c.captures, "");
  const ModelResult off = test::makeModeler(ctx, "pose_icp", "{environment_anchor: false}")->build(c.captures, "");
  ASSERT_EQ(anchored.status, ModelStatus::Success) << anchored.message;
  for (const auto& r : anchored.registrations) EXPECT_TRUE(r.converged) << "cloud " << r.index;
  EXPECT_LT(mean(anchored, c, true), 0.2 * mean(blind, c, true));
  EXPECT_LT(mean(anchored, c, true, true), 0.5 * mean(blind, c, true, true));
  ASSERT_EQ(off.registrations.size(), blind.registrations.size());
  for (std::size_t k = 0; k < off.registrations.size(); ++k)
    EXPECT_TRUE(off.registrations[k].T_world_camera_refined.isApprox(blind.registrations[k].T_world_camera_refined, 0))
        << "environment_anchor: false is the registration without an environment";
}
