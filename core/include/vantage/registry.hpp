#pragma once
// Finds plugin libraries, lists their descriptors, and creates plugins by role and name. A
// library that cannot be used (unreadable, no plugin, another ABI, a name another library
// already defines) is reported by name and skipped; the others keep working.
//
// Libraries are loaded when first needed: the scan reads only each file's plugin section (the
// role and name of every plugin it exports, without loading it), a lookup by role and name loads
// the one library that holds the plugin, and listing everything loads every library. Loading
// all ~30 shipped libraries with their dependencies (PCL, OMPL, Python, ROS ...) cost ~0.1 s in
// every process, most of it the dynamic loader's relocations; a mission needs eight of them.
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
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
  /// Indexes every `*.so` in `directories` (missing directories are skipped: the install folder
  /// need not exist; the CLI checks the folders a user names). Never throws for a bad library:
  /// see problems().
  explicit PluginRegistry(const std::vector<std::string>& directories);
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The build's plugin folder (next to the executable: ../lib/vantage/plugins), the install
  /// folder, then each entry of VANTAGE_PLUGIN_PATH (colon separated).
  static std::vector<std::string> defaultSearchPath();

  /// Every plugin (loads every library).
  const std::deque<PluginInfo>& plugins() const;
  std::vector<const PluginInfo*> plugins(Role role) const;
  const std::vector<std::string>& directories() const { return directories_; }
  /// Libraries that were skipped, with the reason (also for a duplicate name: both files); loads
  /// every library to know.
  const std::vector<LibraryProblem>& problems() const;
  /// The problems found so far without loading more: the files that cannot be read or export no
  /// plugin, duplicate names, and the libraries loaded so far that failed.
  std::vector<LibraryProblem> problemsSoFar() const;

  /// Throws PluginError "unknown scorer 'x'; available: a, b" when missing (or ambiguous).
  const PluginInfo& find(Role role, const std::string& name) const;
  /// nullptr when missing or defined by two libraries (or its library failed to load).
  const PluginInfo* tryFind(Role role, const std::string& name) const;
  /// Why `name` is not available although a library mentions it ("" when nothing is known).
  std::string whyMissing(Role role, const std::string& name) const;
  /// Looks a name up in every role (for `vantage describe NAME`).
  std::vector<const PluginInfo*> findAnyRole(const std::string& name) const;

  /// A new plugin object with its type set; parameters unbound, not configured (use
  /// PluginFactory). The object keeps its library loaded.
  std::shared_ptr<Plugin> instantiate(const PluginInfo& info) const;

 private:
  void indexLibrary(const std::string& file);
  void loadLibrary(const std::string& file) const;  // under mutex_
  void loadAll() const;
  std::vector<std::string> directories_;
  // Filled as libraries are indexed and load (a deque: the PluginInfo pointers handed out stay
  // valid).
  mutable std::recursive_mutex mutex_;
  mutable std::map<std::pair<Role, std::string>, std::string> where_;      // plugin -> its library
  mutable std::map<std::pair<Role, std::string>, std::string> ambiguous_;  // -> "defined in A and in B"
  // Indexed, not loaded yet (scan order), with the section symbols the index read.
  mutable std::vector<std::pair<std::string, std::vector<std::string>>> pending_;
  mutable std::deque<PluginInfo> plugins_;
  mutable std::vector<LibraryProblem> problems_;
};

}  // namespace vantage
