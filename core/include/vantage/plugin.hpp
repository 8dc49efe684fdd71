#pragma once
// The base of every plugin and the export macros. A plugin is a MODULE library exporting one
// descriptor per plugin through BOOST_DLL_ALIAS_SECTIONED in the section "vantage"; the registry
// lists that section without running any code of the library, then loads the descriptors.
#include <string>

#include <boost/dll/alias.hpp>

#include "vantage/parameters.hpp"
#include "vantage/version.hpp"

namespace vantage {

struct MissionContext;

enum class Role { Initializer, Scorer, Optimizer, PathPlanner, CollisionChecker, Executor, Modeler };
constexpr int kRoleCount = 7;
const char* toString(Role role);          ///< "initializer", "path_planner", ...
bool parseRole(const std::string& s, Role& role);

/// Common lifecycle of all roles (as nav2's): the constructor does nothing, configure() does all
/// set-up and may throw (the registry reports the plugin's name with the message), then the role's
/// work calls, and reset() before a new mission on the same object.
class Plugin {
 public:
  virtual ~Plugin();
  /// `context` outlives the plugin; `params` are validated against the plugin's schema.
  virtual void configure(MissionContext& context, const ParamSet& params) = 0;
  virtual void reset() {}
  const std::string& typeName() const { return type_name_; }

 private:
  friend class PluginRegistry;
  std::string type_name_;
};

/// What a plugin library exports per plugin. Plain data so that it can be read before anything
/// of the plugin runs; `abi_version` guards against libraries built for another core.
struct PluginDescriptor {
  int abi_version;
  const char* core_version;
  Role role;
  const char* name;
  const char* summary;
  ParamSchema (*schema)();
  Plugin* (*create)();
};

}  // namespace vantage

/// Section name read by the registry (ELF section names longer than 8 bytes are not portable).
#define VANTAGE_PLUGIN_SECTION vantage

#define VANTAGE_DETAIL_EXPORT_PLUGIN(ROLE_ENUM, ROLE_TOKEN, NAME, CLASS, SUMMARY)                    \
  namespace vantage_plugin_##ROLE_TOKEN##_##NAME {                                                  \
    ::vantage::Plugin* create() { return new CLASS(); }                                             \
    ::vantage::ParamSchema schema() { return CLASS::declareParameters(); }                          \
    const ::vantage::PluginDescriptor descriptor{VANTAGE_PLUGIN_ABI_VERSION, VANTAGE_VERSION_STRING, \
                                                 ::vantage::Role::ROLE_ENUM, #NAME, SUMMARY,        \
                                                 &schema, &create};                                 \
  }                                                                                                 \
  BOOST_DLL_ALIAS_SECTIONED(vantage_plugin_##ROLE_TOKEN##_##NAME::descriptor,                       \
                            vantage_##ROLE_TOKEN##_##NAME, VANTAGE_PLUGIN_SECTION)

// One macro per role. NAME is the type name used in YAML (an identifier); CLASS derives from the
// role's interface and has `static vantage::ParamSchema declareParameters()`.
#define VANTAGE_EXPORT_INITIALIZER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Initializer, initializer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_SCORER(NAME, CLASS, SUMMARY) VANTAGE_DETAIL_EXPORT_PLUGIN(Scorer, scorer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_OPTIMIZER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Optimizer, optimizer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_PATH_PLANNER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(PathPlanner, path_planner, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_COLLISION_CHECKER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(CollisionChecker, collision_checker, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_EXECUTOR(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Executor, executor, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_MODELER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Modeler, modeler, NAME, CLASS, SUMMARY)
