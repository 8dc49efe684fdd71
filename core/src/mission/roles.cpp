// Stage 2: the mission's roles, in the order their declared needs give.
#include <cmath>

#include "stages.hpp"
#include "vantage/errors.hpp"

namespace vantage::mission {

namespace {
// The initial views, checked: the roles configured after the initializer size their work on them
// (an exhaustive grid around each view, a snapshot covering them).
std::vector<View> initialViews(Initializer& initializer) {
  std::vector<View> views = callPlugin(initializer, Role::Initializer, "computing the initial views",
                                       [&] { return initializer.initialViews(); });
  if (views.empty()) throw PluginError("initializer '" + initializer.type() + "' returned no views");
  for (std::size_t i = 0; i < views.size(); ++i)
    if (!views[i].position_m.allFinite() || !std::isfinite(views[i].yaw_rad) || !std::isfinite(views[i].tilt_rad))
      throw PluginError("initializer '" + initializer.type() + "' returned a non-finite view (#" + std::to_string(i) +
                        ")");
  return views;
}
}  // namespace

std::shared_ptr<Modeler> createModeler(const MissionConfig& cfg, const PluginRegistry& registry, PlanningContext& ctx) {
  return PluginFactory(registry, ctx).modeler(cfg.role(Role::Modeler));
}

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
        ctx.setInitialViews(initialViews(*r.initializer));
        break;
      case Role::Optimizer:
        r.optimizer = make.optimizer(c, *r.scorer, *r.collision);
        break;
      case Role::PathPlanner:
        r.planner = make.pathPlanner(c, *r.collision);
        break;
      case Role::Modeler:
        r.modeler = createModeler(cfg, registry, ctx);
        break;
    }
  }
  return r;
}

}  // namespace vantage::mission
