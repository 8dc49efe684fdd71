#pragma once
// Finds plugin libraries, lists their descriptors, and creates plugins by role and name.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/plugin.hpp"

namespace boost {
namespace dll {
class shared_library;
}
}  // namespace boost

namespace vantage {

struct PluginInfo {
  Role role;
  std::string name;
  std::string summary;
  std::string library;  ///< file it came from
  ParamSchema schema;
  const PluginDescriptor* descriptor = nullptr;
  std::shared_ptr<boost::dll::shared_library> handle;
};

class PluginRegistry {
 public:
  /// Scans every `*.so` in `directories` (missing directories are ignored). Throws PluginError on a
  /// library that cannot be loaded, exports no plugin, was built for another core ABI, or defines
  /// a name that another library already defines for the same role (naming both files).
  explicit PluginRegistry(const std::vector<std::string>& directories);
  ~PluginRegistry();

  /// The build's plugin folder (next to the executable: ../lib/vantage/plugins), the install
  /// folder, then each entry of VANTAGE_PLUGIN_PATH (colon separated).
  static std::vector<std::string> defaultSearchPath();

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  std::vector<const PluginInfo*> plugins(Role role) const;
  const std::vector<std::string>& directories() const { return directories_; }

  /// Throws PluginError "unknown scorer 'x'; available: a, b" when missing.
  const PluginInfo& find(Role role, const std::string& name) const;
  const PluginInfo* tryFind(Role role, const std::string& name) const;
  /// Looks a name up in every role (for `vantage describe NAME`).
  std::vector<const PluginInfo*> findAnyRole(const std::string& name) const;

  /// A new, unconfigured plugin. The returned object keeps its library loaded.
  template <class T>
  std::shared_ptr<T> create(Role role, const std::string& name) const {
    std::shared_ptr<Plugin> p = createPlugin(role, name);
    auto t = std::dynamic_pointer_cast<T>(p);
    if (!t) throw PluginError("plugin '" + name + "' does not implement role " + toString(role));
    return t;
  }
  std::shared_ptr<Plugin> createPlugin(Role role, const std::string& name) const;

 private:
  void scanLibrary(const std::string& file);
  std::vector<std::string> directories_;
  std::vector<PluginInfo> plugins_;
};

/// Calls plugin->configure(), rethrowing any exception as PluginError naming the plugin.
void configurePlugin(Plugin& plugin, Role role, MissionContext& context, const ParamSet& params);

}  // namespace vantage
