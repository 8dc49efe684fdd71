// Stage 2: the mission's roles, in the order their declared needs give.
#include <spdlog/spdlog.h>

#include "stages.hpp"
#include "vantage/errors.hpp"

namespace vantage::mission {

Roles createRoles(const MissionConfig& cfg, const PluginRegistry& registry, PlanningContext& ctx,
                  const sim::Scene* ground_truth) {
  Roles r;
  const PluginFactory make(registry, ctx);
  for (Role role : configureOrder()) {
    const PluginConfig& c = cfg.role(role);
    switch (role) {
      case Role::CollisionChecker:
        r.collision = make.collisionChecker(c);
        break;
      case Role::Executor:
        r.executor = make.executor(c, ground_truth);
        ctx.setPoseErrorModel(r.executor->poseErrorModel());
        ctx.setUavView(r.executor->currentView());
        break;
      case Role::Scorer:
        r.scorer = make.scorer(c);
        break;
      case Role::Initializer:
        r.initializer = make.initializer(c);
        break;
      case Role::Optimizer:
        r.optimizer = make.optimizer(c, *r.scorer, *r.collision);
        break;
      case Role::PathPlanner:
        r.planner = make.pathPlanner(c, *r.collision);
        break;
      case Role::Modeler:
        r.modeler = make.modeler(c);
        break;
    }
  }
  std::vector<View> initial = r.initializer->initialViews();
  if (initial.empty()) throw PluginError("initializer '" + r.initializer->type() + "' returned no views");
  for (std::size_t i = 0; i < initial.size(); ++i)
    if (!initial[i].position_m.allFinite() || !std::isfinite(initial[i].yaw_rad) || !std::isfinite(initial[i].tilt_rad))
      throw PluginError("initializer '" + r.initializer->type() + "' returned a non-finite view (#" +
                        std::to_string(i) + ")");
  ctx.setInitialViews(std::move(initial));
  return r;
}

}  // namespace vantage::mission
