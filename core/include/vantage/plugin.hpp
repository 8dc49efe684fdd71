#pragma once
// The base of every plugin and the export macros. A plugin is a MODULE library exporting one
// descriptor per plugin through BOOST_DLL_ALIAS_SECTIONED in the section "vantage"; the registry
// reads that section's symbol names, loads the library and reads the descriptors.
//
// What counts as the plugin ABI (VANTAGE_PLUGIN_ABI_VERSION, checked when a library is loaded):
// the layout of PluginDescriptor, the role interfaces in roles/ (their virtual functions and the
// types they pass: View, Capture, PlanningContext, the result structs), Plugin, ParamSchema and
// ParamBinder, and the helpers a plugin embeds whose functions live in the core (ViewRayCaster,
// RayCastingScorer and the snapshots they hold). Any change to those bumps the number; a library
// built for another number is reported and skipped. Adding a free function or a new header does not.
#include <boost/dll/alias.hpp>
#include <string>
#include <type_traits>

#include "vantage/parameters.hpp"
#include "vantage/version.hpp"

namespace vantage {

enum class Role : int { Initializer, Scorer, Optimizer, PathPlanner, CollisionChecker, Executor, Modeler };
constexpr int kRoleCount = 7;
const char* toString(Role role);  ///< "initializer", "path_planner", ...
bool parseRole(const std::string& s, Role& role);

/// Common lifecycle of all roles (as nav2's): the constructor does nothing; the mission writes
/// the validated parameters into the bound members (ParamBinder), hands the plugin the roles it
/// needs through its role's configure(), which does all set-up and may throw; then the role's
/// work calls. A plugin object serves one mission: the next mission creates new ones.
class Plugin {
 public:
  virtual ~Plugin();
  /// The instance name: the config key the plugin was created for ("scorer", "scorer.inner").
  /// It names the plugin in logs and keys its random stream.
  const std::string& name() const { return name_; }
  /// The plugin type, as written in YAML ("gaussian").
  const std::string& type() const { return type_; }

 private:
  friend class PluginFactory;
  friend class PluginRegistry;
  std::string name_, type_;
};

/// What a plugin library exports per plugin. Plain data, so that it can be read before any of
/// the plugin runs; `abi_version` guards against libraries built for another core.
struct PluginDescriptor {
  int abi_version;
  Role role;
  const char* name;
  const char* summary;
  ParamSchema (*schema)();  ///< declared parameters, bound to the class's members
  Plugin* (*create)();
};

}  // namespace vantage

/// Section name read by the registry (ELF section names longer than 8 bytes are not portable).
#define VANTAGE_PLUGIN_SECTION vantage

#define VANTAGE_DETAIL_EXPORT_PLUGIN(BASE, ROLE_ENUM, ROLE_TOKEN, NAME, CLASS, SUMMARY)                              \
  static_assert(std::is_base_of_v<::vantage::BASE, CLASS>,                                                           \
                "VANTAGE_EXPORT_*: " #CLASS " does not derive from vantage::" #BASE ", the role it is exported as"); \
  namespace vantage_plugin_##ROLE_TOKEN##_##NAME {                                                                   \
    ::vantage::Plugin* create() { return new CLASS(); }                                                              \
    ::vantage::ParamSchema schema() { return ::vantage::schemaOf<CLASS>(); }                                         \
    const ::vantage::PluginDescriptor descriptor{                                                                    \
        VANTAGE_PLUGIN_ABI_VERSION, ::vantage::Role::ROLE_ENUM, #NAME, SUMMARY, &schema, &create};                   \
  }                                                                                                                  \
  BOOST_DLL_ALIAS_SECTIONED(vantage_plugin_##ROLE_TOKEN##_##NAME::descriptor, vantage_##ROLE_TOKEN##_##NAME,         \
                            VANTAGE_PLUGIN_SECTION)

// One macro per role. NAME is the type name used in YAML (an identifier); CLASS derives from the
// role's interface (checked at compile time) and has
// `static void declareParameters(vantage::ParamBinder<CLASS>&)`.
#define VANTAGE_EXPORT_INITIALIZER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Initializer, Initializer, initializer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_SCORER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Scorer, Scorer, scorer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_OPTIMIZER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Optimizer, Optimizer, optimizer, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_PATH_PLANNER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(PathPlanner, PathPlanner, path_planner, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_COLLISION_CHECKER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(CollisionChecker, CollisionChecker, collision_checker, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_EXECUTOR(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Executor, Executor, executor, NAME, CLASS, SUMMARY)
#define VANTAGE_EXPORT_MODELER(NAME, CLASS, SUMMARY) \
  VANTAGE_DETAIL_EXPORT_PLUGIN(Modeler, Modeler, modeler, NAME, CLASS, SUMMARY)
