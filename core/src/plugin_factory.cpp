#include "vantage/plugin_factory.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <tuple>

#include "vantage/errors.hpp"
#include "vantage/yaml_file.hpp"

namespace vantage {

namespace {
// Runs a plugin's configure(), rethrowing any exception as PluginError naming the plugin.
template <class Fn>
void configureNamed(const Plugin& p, Role role, Fn&& configure) {
  try {
    configure();
  } catch (const std::exception& e) {
    throw PluginError(pluginLabel(p, role) + " failed to configure: " + e.what());
  }
}

// A scorer or collision checker handed to another plugin (the optimizer's, the planner's, a
// scorer's inner one), each call wrapped in callPlugin: what it throws is named as its own
// failure, not as the failure of the plugin that called it.
inline std::string forWhom(const std::string& what, const char* caller) {
  return caller ? what + " for " + caller : what;
}

class GuardedScorer final : public Scorer {
 public:
  GuardedScorer(Scorer& inner, std::shared_ptr<Scorer> keep, const char* caller)
      : inner_(inner), keep_(std::move(keep)), doing_(forWhom("scoring views", caller)) {}
  void configure(const PlanningContext&) override {}
  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    callPlugin(inner_, Role::Scorer, doing_.c_str(), [&] { inner_.scoreBatch(views, scores); });
  }

 private:
  Scorer& inner_;
  std::shared_ptr<Scorer> keep_;  // a nested scorer: the guard owns it
  std::string doing_;
};

class GuardedCollisionChecker final : public CollisionChecker {
 public:
  GuardedCollisionChecker(const CollisionChecker& inner, std::shared_ptr<CollisionChecker> keep, const char* caller)
      : inner_(inner),
        keep_(std::move(keep)),
        point_(forWhom("checking a position", caller)),
        segment_(forWhom("checking a segment", caller)) {}
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override {
    return callPlugin(inner_, Role::CollisionChecker, point_.c_str(), [&] { return inner_.isFree(p); });
  }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    return callPlugin(inner_, Role::CollisionChecker, segment_.c_str(), [&] { return inner_.isSegmentFree(a, b); });
  }

 private:
  const CollisionChecker& inner_;
  std::shared_ptr<CollisionChecker> keep_;
  std::string point_, segment_;
};

// A plugin together with the guards it was handed: they live exactly as long as it does (the
// plugin goes first, since it holds references to them).
template <class R, class... Guards>
struct WithGuards {
  std::tuple<Guards...> guards;
  std::shared_ptr<R> plugin;
};

template <class R>
std::shared_ptr<R> as(std::shared_ptr<Plugin> p) {
  auto r = std::dynamic_pointer_cast<R>(p);
  // The export macro checks the base class at compile time; this guards hand-made descriptors.
  if (!r) throw PluginError("plugin '" + p->type() + "' does not implement the role it is registered for");
  return r;
}
}  // namespace

void PluginFactory::sameIdentity(Plugin& guard, const Plugin& guarded) {
  guard.name_ = guarded.name_;
  guard.type_ = guarded.type_;
}

std::string pluginLabel(const Plugin& p, Role role) {
  std::string who = std::string(toString(role)) + " '" + p.type() + "'";
  if (p.name() != toString(role)) who += " (" + p.name() + ")";
  return who;
}

const std::vector<Role>& roleDependencies(Role role) {
  static const std::vector<Role> kNone;
  static const std::vector<Role> kScorer = {Role::Executor};
  static const std::vector<Role> kOptimizer = {Role::Scorer, Role::CollisionChecker};
  static const std::vector<Role> kPlanner = {Role::CollisionChecker};
  switch (role) {
    case Role::Scorer:
      return kScorer;
    case Role::Optimizer:
      return kOptimizer;
    case Role::PathPlanner:
      return kPlanner;
    default:
      return kNone;
  }
}

std::vector<Role> configureOrder() {
  std::vector<Role> order;
  std::vector<bool> done(kRoleCount, false);
  while (int(order.size()) < kRoleCount) {
    bool progressed = false;
    for (int r = 0; r < kRoleCount; ++r) {
      if (done[r]) continue;
      bool ready = true;
      for (Role d : roleDependencies(static_cast<Role>(r))) ready = ready && done[static_cast<int>(d)];
      if (!ready) continue;
      order.push_back(static_cast<Role>(r));
      done[r] = progressed = true;
      break;  // restart: ties go in declaration order
    }
    if (!progressed) throw std::logic_error("the role dependencies have a cycle");
  }
  return order;
}

PluginFactory::PluginFactory(const PluginRegistry& registry, const PlanningContext& context)
    : registry_(registry), context_(context) {}

std::shared_ptr<Plugin> PluginFactory::prepare(Role role, const PluginConfig& config, const std::string& name) const {
  const PluginInfo& info = config.info ? *config.info : registry_.find(role, config.type);
  if (info.role != role)
    throw PluginError("plugin '" + config.type + "' is a " + toString(info.role) + ", not a " + toString(role));
  std::shared_ptr<Plugin> p = registry_.instantiate(info);
  p->name_ = name;
  configureNamed(*p, role, [&] {
    info.schema.apply(*p, config.params,
                      [&](const std::string& key, const PluginConfig& inner) { return nested(name, key, inner); });
  });
  return p;
}

std::shared_ptr<Plugin> PluginFactory::nested(const std::string& owner, const std::string& key,
                                              const PluginConfig& config) const {
  const std::string name = owner + "." + key;
  const Role role = config.info ? config.info->role : Role::Scorer;
  switch (role) {
    case Role::Scorer: {
      std::shared_ptr<Scorer> inner = scorer(config, name);
      auto guard = std::make_shared<GuardedScorer>(*inner, inner, nullptr);
      sameIdentity(*guard, *inner);
      return guard;
    }
    case Role::Initializer:
      return initializer(config, name);
    case Role::CollisionChecker: {
      std::shared_ptr<CollisionChecker> inner = collisionChecker(config, name);
      auto guard = std::make_shared<GuardedCollisionChecker>(*inner, inner, nullptr);
      sameIdentity(*guard, *inner);
      return guard;
    }
    case Role::Modeler:
      return modeler(config, name);
    default:
      throw PluginError(name + ": a nested " + std::string(toString(role)) +
                        " is not supported (it needs roles only the mission can hand it)");
  }
}

std::shared_ptr<Initializer> PluginFactory::initializer(const PluginConfig& c, const std::string& name) const {
  auto p = as<Initializer>(prepare(Role::Initializer, c, name));
  configureNamed(*p, Role::Initializer, [&] { p->configure(context_); });
  return p;
}

std::shared_ptr<Scorer> PluginFactory::scorer(const PluginConfig& c, const std::string& name) const {
  auto p = as<Scorer>(prepare(Role::Scorer, c, name));
  configureNamed(*p, Role::Scorer, [&] { p->configure(context_); });
  return p;
}

std::shared_ptr<CollisionChecker> PluginFactory::collisionChecker(const PluginConfig& c,
                                                                  const std::string& name) const {
  auto p = as<CollisionChecker>(prepare(Role::CollisionChecker, c, name));
  configureNamed(*p, Role::CollisionChecker, [&] { p->configure(context_); });
  return p;
}

std::shared_ptr<Optimizer> PluginFactory::optimizer(const PluginConfig& c, Scorer& scorer,
                                                    const CollisionChecker& collision, const std::string& name) const {
  using Owned = WithGuards<Optimizer, GuardedScorer, GuardedCollisionChecker>;
  auto owned = std::make_shared<Owned>(Owned{
      {GuardedScorer(scorer, nullptr, "the optimizer"), GuardedCollisionChecker(collision, nullptr, "the optimizer")},
      as<Optimizer>(prepare(Role::Optimizer, c, name))});
  GuardedScorer& guarded_scorer = std::get<0>(owned->guards);
  GuardedCollisionChecker& guarded_collision = std::get<1>(owned->guards);
  sameIdentity(guarded_scorer, scorer);
  sameIdentity(guarded_collision, collision);
  Optimizer& p = *owned->plugin;
  configureNamed(p, Role::Optimizer, [&] { p.configure(context_, guarded_scorer, guarded_collision); });
  return std::shared_ptr<Optimizer>(owned, &p);
}

std::shared_ptr<PathPlanner> PluginFactory::pathPlanner(const PluginConfig& c, const CollisionChecker& collision,
                                                        const std::string& name) const {
  using Owned = WithGuards<PathPlanner, GuardedCollisionChecker>;
  auto owned = std::make_shared<Owned>(Owned{{GuardedCollisionChecker(collision, nullptr, "the path planner")},
                                             as<PathPlanner>(prepare(Role::PathPlanner, c, name))});
  GuardedCollisionChecker& guarded_collision = std::get<0>(owned->guards);
  sameIdentity(guarded_collision, collision);
  PathPlanner& p = *owned->plugin;
  configureNamed(p, Role::PathPlanner, [&] { p.configure(context_, guarded_collision); });
  return std::shared_ptr<PathPlanner>(owned, &p);
}

std::shared_ptr<Executor> PluginFactory::executor(const PluginConfig& c, const sim::Scene* ground_truth,
                                                  const std::string& name) const {
  auto p = as<Executor>(prepare(Role::Executor, c, name));
  configureNamed(*p, Role::Executor, [&] { p->configure(context_, ground_truth); });
  return p;
}

std::shared_ptr<Modeler> PluginFactory::modeler(const PluginConfig& c, const std::string& name) const {
  auto p = as<Modeler>(prepare(Role::Modeler, c, name));
  configureNamed(*p, Role::Modeler, [&] { p->configure(context_); });
  return p;
}

PluginConfig PluginFactory::config(Role role, const std::string& type, const std::string& yaml) const {
  const PluginInfo& info = registry_.find(role, type);
  PluginConfig c;
  c.type = type;
  c.info = &info;
  const std::string source = "<" + std::string(toString(role)) + " " + type + ">";
  c.params = validateParams(info.schema, parseYaml(yaml, source), source, toString(role), {"type"}, &registry_);
  return c;
}

}  // namespace vantage
