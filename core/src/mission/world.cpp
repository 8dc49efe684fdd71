// Stage 1: the world a mission plans in, and the checks only it can make.
#include <filesystem>

#include "stages.hpp"
#include "vantage/errors.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/parallel.hpp"

namespace fs = std::filesystem;

namespace vantage::mission {

namespace {

// The "given map" of thesis §1: every surface of the scene but the target, as occupied cells.
void insertEnvironmentPrior(WorldModel& map, const sim::Scene& scene, const Box3d& region) {
  const double res = map.resolution();
  for (const auto& o : scene.objects()) {
    if (o.is_target) continue;
    const std::size_t n = static_cast<std::size_t>(o.mesh.area() / (0.25 * res * res)) + 1;
    for (const auto& p : sampleSurface(o.mesh, std::min<std::size_t>(n, 4000000), 7)) {
      if (!region.contains(p.cast<double>())) continue;
      map.setCell(p.cast<double>(), map.options().clamp_max);
    }
  }
  map.finishEdits();
}

std::string vec(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%g, %g, %g]", v.x(), v.y(), v.z());
  return b;
}

}  // namespace

std::shared_ptr<const sim::Scene> buildScene(const MissionConfig& cfg) {
  const SceneConfig& s = cfg.scene;
  if (s.none()) return nullptr;
  const std::string base = cfg.source.empty() ? "" : fs::path(cfg.source).parent_path().string();
  auto resolve = [&](const std::string& p) {
    if (p.empty() || fs::path(p).is_absolute() || base.empty()) return p;
    // Relative to the config file when it exists there, else to the working directory.
    const fs::path rel = fs::path(base) / p;
    return fs::exists(rel) ? rel.string() : p;
  };
  auto scene = std::make_shared<sim::Scene>(
      s.name == "file" ? sim::loadSceneFile(resolve(s.file))
                       : sim::makeBuiltinScene(s.name, s.object, resolve(s.object_mesh), s.object_mesh_y_up));
  scene->build();
  return scene;
}

World buildWorld(const MissionConfig& cfg, std::shared_ptr<const sim::Scene> scene, bool with_prior) {
  World w;
  w.scene = std::move(scene);
  // The target as the operator gives it; the scene's rough size where the config is silent.
  TargetObject object = w.scene ? w.scene->target : TargetObject{};
  if (cfg.target.center) object.center_m = *cfg.target.center;
  if (cfg.target.radius_m) object.radius_m = *cfg.target.radius_m;
  if (cfg.target.height_m) object.height_m = *cfg.target.height_m;
  w.target = TargetVolume(object, cfg.target.scale, cfg.target.shape);
  w.camera = cfg.camera.model();
  w.workspace = cfg.workspace.min ? Box3d(*cfg.workspace.min, *cfg.workspace.max) : w.scene->workspace;
  w.uav.radius_m = cfg.uav.radius_m;
  w.uav.max_speed_mps = cfg.uav.max_speed_mps;
  w.uav.max_yaw_rate_radps = deg2rad(cfg.uav.max_yaw_rate_dps);
  const Eigen::Vector3d start =
      cfg.uav.start_position
          ? *cfg.uav.start_position
          : Eigen::Vector3d(w.workspace.max().x() - 0.3, w.workspace.max().y() - 0.3, w.workspace.min().z() + 0.2);
  w.uav.start = View(start, deg2rad(cfg.uav.start_yaw_deg), 0.0);

  // What cannot be meant: a UAV starting outside where it may fly, a target outside it, a target
  // volume too large to count.
  const std::string ws = vec(w.workspace.min()) + " .. " + vec(w.workspace.max());
  if (!w.workspace.contains(start))
    throw ConfigError(cfg.where("uav.start_position") + ": uav.start_position = " + vec(start) +
                      " lies outside the workspace " + ws + "; the UAV must start where it may fly");
  if (!w.workspace.contains(object.center_m))
    throw ConfigError(cfg.where("target.center") + ": the target's centre " + vec(object.center_m) +
                      " lies outside the workspace " + ws + " (target.center, or the scene's target)");
  const Eigen::Vector3d cells = w.target.box().sizes() / cfg.map.resolution_m;
  checkBudget(cells.prod(), cfg.budget.max_target_cells,
              "the target volume (" + vec(w.target.box().sizes()) +
                  " m at map.resolution_m = " + std::to_string(cfg.map.resolution_m) + ")",
              "cells", "max_target_cells",
              "shrink target.radius_m, target.height_m or target.scale, or coarsen map.resolution_m");
  // The environment prior samples every surface up to the map's resolution.
  w.map = std::make_unique<WorldModel>(cfg.map.options(w.camera.far_m));
  if (cfg.map.prior == MapPrior::Environment && w.scene) {
    for (const auto& o : w.scene->objects())
      if (!o.is_target) w.environment.append(o.mesh);
    if (with_prior) {
      Box3d region = w.workspace;
      region.extend(w.target.box());
      insertEnvironmentPrior(*w.map, *w.scene, region);
    }
  }
  return w;
}

}  // namespace vantage::mission
