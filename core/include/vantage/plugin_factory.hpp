#pragma once
// Creates plugins for a mission (or a tool, a test, Python): instantiates the type, writes the
// validated parameters into its bound members (creating nested plugins first), then calls its
// role's configure() with the roles it needs. Errors name the role, the instance and the type.
#include <memory>
#include <string>
#include <vector>

#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"

namespace vantage {

namespace sim {
class Scene;
}

/// The roles a role needs configured before it: an optimizer is handed the scorer and the
/// collision checker, a path planner the checker; scorers read the executor's pose error model
/// from the context (PlanningContext::poseErrorModel()).
const std::vector<Role>& roleDependencies(Role role);
/// Every role once, each after the roles it needs (a topological order of roleDependencies,
/// ties in declaration order).
std::vector<Role> configureOrder();

/// How errors name a plugin: "scorer 'gaussian'", with the instance where it is not the role's
/// own ("scorer 'gaussian' (scorer.inner)").
std::string pluginLabel(const Plugin& plugin, Role role);

/// Runs one piece of a plugin's work. An exception of the plugin's own (anything but an Error,
/// whose message already says what and where) comes back as a PluginError naming the plugin
/// and what it was doing: the user reads whose failure it was, not "internal error".
template <class F>
decltype(auto) callPlugin(const Plugin& plugin, Role role, const char* doing, F&& work) {
  try {
    return work();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(pluginLabel(plugin, role) + " failed while " + doing + ": " + e.what());
  }
}

class PluginFactory {
 public:
  /// Both must outlive the factory and every plugin it makes.
  PluginFactory(const PluginRegistry& registry, const PlanningContext& context);

  std::shared_ptr<Initializer> initializer(const PluginConfig& config, const std::string& name = "initializer") const;
  std::shared_ptr<Scorer> scorer(const PluginConfig& config, const std::string& name = "scorer") const;
  std::shared_ptr<CollisionChecker> collisionChecker(const PluginConfig& config,
                                                     const std::string& name = "collision_checker") const;
  std::shared_ptr<Optimizer> optimizer(const PluginConfig& config, Scorer& scorer, const CollisionChecker& collision,
                                       const std::string& name = "optimizer") const;
  std::shared_ptr<PathPlanner> pathPlanner(const PluginConfig& config, const CollisionChecker& collision,
                                           const std::string& name = "path_planner") const;
  /// `ground_truth`: the simulated scene (nullptr when the mission has none).
  std::shared_ptr<Executor> executor(const PluginConfig& config, const sim::Scene* ground_truth,
                                     const std::string& name = "executor") const;
  std::shared_ptr<Modeler> modeler(const PluginConfig& config, const std::string& name = "modeler") const;

  /// A validated config for plugin `type` of `role` from YAML text (defaults for the rest);
  /// throws ConfigError as a config file would.
  PluginConfig config(Role role, const std::string& type, const std::string& yaml = "{}") const;

  const PlanningContext& context() const { return context_; }

 private:
  /// Instantiates, binds the parameters (nested plugins made first), names the instance.
  std::shared_ptr<Plugin> prepare(Role role, const PluginConfig& config, const std::string& name) const;
  std::shared_ptr<Plugin> nested(const std::string& owner, const std::string& key, const PluginConfig& config) const;
  /// A guard answers to the guarded plugin's name and type (Plugin lets only the factory set them).
  static void sameIdentity(Plugin& guard, const Plugin& guarded);
  const PluginRegistry& registry_;
  const PlanningContext& context_;
};

}  // namespace vantage
