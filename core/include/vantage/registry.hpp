#pragma once
// Finds plugin libraries, lists their descriptors, and creates plugins by role and name. A
// library that cannot be used (unreadable, no plugin, another ABI, a name another library
// already defines) is reported by name and skipped; the others keep working.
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
  // Declared first so that it is destroyed last: the schema's functions live in the library.
  std::shared_ptr<boost::dll::shared_library> handle;
  Role role = Role::Scorer;
  std::string name;
  std::string summary;
  std::string library;  ///< file it came from
  ParamSchema schema;
  const PluginDescriptor* descriptor = nullptr;
};

/// A library found in the plugin path that could not be used, and why.
struct LibraryProblem {
  std::string library;
  std::string error;
};

class PluginRegistry {
 public:
  /// Scans every `*.so` in `directories` (missing directories are skipped: the install folder
  /// need not exist; the CLI checks the folders a user names). Never throws for a bad library:
  /// see problems().
  explicit PluginRegistry(const std::vector<std::string>& directories);
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The build's plugin folder (next to the executable: ../lib/vantage/plugins), the install
  /// folder, then each entry of VANTAGE_PLUGIN_PATH (colon separated).
  static std::vector<std::string> defaultSearchPath();

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  std::vector<const PluginInfo*> plugins(Role role) const;
  const std::vector<std::string>& directories() const { return directories_; }
  /// Libraries that were skipped, with the reason (also for a duplicate name: both files).
  const std::vector<LibraryProblem>& problems() const { return problems_; }

  /// Throws PluginError "unknown scorer 'x'; available: a, b" when missing (or ambiguous).
  const PluginInfo& find(Role role, const std::string& name) const;
  /// nullptr when missing or defined by two libraries.
  const PluginInfo* tryFind(Role role, const std::string& name) const;
  /// Why `name` is not available although a library mentions it ("" when nothing is known).
  std::string whyMissing(Role role, const std::string& name) const;
  /// Looks a name up in every role (for `vantage describe NAME`).
  std::vector<const PluginInfo*> findAnyRole(const std::string& name) const;

  /// A new plugin object with its type set; parameters unbound, not configured (use
  /// PluginFactory). The object keeps its library loaded.
  std::shared_ptr<Plugin> instantiate(const PluginInfo& info) const;

 private:
  void scanLibrary(const std::string& file);
  std::vector<std::string> directories_;
  std::vector<PluginInfo> plugins_;
  std::vector<LibraryProblem> problems_;
  std::map<std::pair<Role, std::string>, std::string> ambiguous_;  // -> "defined in A and in B"
};

}  // namespace vantage
