#include "vantage/registry.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/version.hpp"

namespace fs = std::filesystem;

namespace vantage {

PluginRegistry::PluginRegistry(const std::vector<std::string>& directories) {
  std::vector<std::string> seen;
  for (const auto& d : directories) {
    std::error_code ec;
    if (d.empty() || !fs::is_directory(d, ec)) continue;
    const std::string canon = fs::canonical(d, ec).string();
    if (std::find(seen.begin(), seen.end(), canon) != seen.end()) continue;
    seen.push_back(canon);
    directories_.push_back(canon);
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(canon, ec))
      if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());  // deterministic order and messages
    for (const auto& f : files) indexLibrary(f);
  }
}

PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::defaultSearchPath() {
  std::vector<std::string> dirs;
  boost::dll::fs::error_code ec;
  const fs::path exe = boost::dll::program_location(ec).string();
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "lib" / "vantage" / "plugins").string());
  // Beside this library: a host that is not ours (python3 importing the vantage module) finds
  // the plugins of the build or install tree the library came from.
  const fs::path self = boost::dll::this_line_location(ec).string();
  if (!ec) {
    std::error_code fs_ec;  // canonical: the loader may name the library through an RPATH's ".."
    const std::string beside = (fs::weakly_canonical(self, fs_ec).parent_path() / "vantage" / "plugins").string();
    if (std::find(dirs.begin(), dirs.end(), beside) == dirs.end()) dirs.push_back(beside);
  }
  dirs.push_back(VANTAGE_INSTALL_PLUGIN_DIR);
  if (const char* env = std::getenv("VANTAGE_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) dirs.push_back(item);
  }
  return dirs;
}

namespace {
// The plugin a section symbol names (VANTAGE_DETAIL_EXPORT_PLUGIN: vantage_<role>_<name>).
bool parseSymbol(const std::string& sym, Role& role, std::string& name) {
  for (int r = 0; r < kRoleCount; ++r) {
    const std::string prefix = std::string("vantage_") + toString(static_cast<Role>(r)) + "_";
    if (sym.size() > prefix.size() && sym.compare(0, prefix.size(), prefix) == 0) {
      role = static_cast<Role>(r);
      name = sym.substr(prefix.size());
      return true;
    }
  }
  return false;
}
}  // namespace

void PluginRegistry::indexLibrary(const std::string& file) {
  auto problem = [&](const std::string& what) { problems_.push_back({file, what}); };
  std::vector<std::string> symbols;
  try {
    boost::dll::library_info info(file);
    symbols = info.symbols(BOOST_PP_STRINGIZE(VANTAGE_PLUGIN_SECTION));
  } catch (const std::exception& e) {
    return problem(std::string("cannot read plugin library: ") + e.what());
  }
  if (symbols.empty())
    return problem(
        std::string("exports no Vantage plugin (no symbols in section '") +
        BOOST_PP_STRINGIZE(VANTAGE_PLUGIN_SECTION) +
                           "'); was it built with a VANTAGE_EXPORT_* macro? Remove it from the plugin path.");
  bool named = true;
  for (const auto& sym : symbols) {
    Role role;
    std::string name;
    if (!parseSymbol(sym, role, name)) {
      named = false;  // not from our macro: only loading it tells what it holds
      continue;
    }
    const auto key = std::make_pair(role, name);
    auto it = where_.find(key);
    if (it == where_.end()) {
      where_[key] = file;
    } else if (it->second != file) {
      const std::string both = "defined in '" + it->second + "' and in '" + file + "'";
      if (!ambiguous_.count(key)) ambiguous_[key] = both;
      problem(std::string("duplicate ") + toString(role) + " '" + name + "': " + both +
              "; remove one from the plugin path");
    }
  }
  pending_.push_back({file, std::move(symbols)});
  if (!named) loadLibrary(file);
}

void PluginRegistry::loadLibrary(const std::string& name) const {
  const auto at = std::find_if(pending_.begin(), pending_.end(), [&](const auto& p) { return p.first == name; });
  if (at == pending_.end()) return;  // loaded already, or never indexed
  // Moved out first: `name` may be the entry's own file name.
  const std::string file = std::move(at->first);
  const std::vector<std::string> symbols = std::move(at->second);
  pending_.erase(at);
  auto problem = [&](const std::string& what) { problems_.push_back({file, what}); };
  auto lib = std::make_shared<boost::dll::shared_library>();
  try {
    lib->load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    return problem(std::string("cannot load plugin library: ") + e.what());
  }
  for (const auto& sym : symbols) {
    const PluginDescriptor* d = nullptr;
    try {
      d = &lib->get_alias<const PluginDescriptor>(sym);
    } catch (const std::exception& e) {
      problem("cannot read plugin '" + sym + "': " + e.what());
      continue;
    }
    if (d->abi_version != VANTAGE_PLUGIN_ABI_VERSION) {
      problem("was built against Vantage plugin ABI " + std::to_string(d->abi_version) +
              ", this core (" VANTAGE_VERSION_STRING ") has ABI " + std::to_string(VANTAGE_PLUGIN_ABI_VERSION) +
              "; rebuild the plugin");
      return;  // nothing else of the library can be trusted
    }
    const auto key = std::make_pair(d->role, std::string(d->name));
    if (ambiguous_.count(key)) continue;  // reported when indexed
    const auto w = where_.find(key);
    if (w != where_.end() && w->second != file) {
      // A symbol the index could not name (not from our macro) defines a name another has.
      const std::string both = "defined in '" + w->second + "' and in '" + file + "'";
      ambiguous_[key] = both;
      problem(std::string("duplicate ") + toString(d->role) + " '" + d->name + "': " + both +
              "; remove one from the plugin path");
      continue;
    }
    where_[key] = file;
    PluginInfo info;
    info.handle = lib;
    info.role = d->role;
    info.name = d->name;
    info.summary = d->summary;
    info.library = file;
    info.descriptor = d;
    try {
      info.schema = d->schema();
    } catch (const std::exception& e) {
      problem(std::string("plugin '") + d->name + "' failed to declare its parameters: " + e.what());
      continue;
    }
    plugins_.push_back(std::move(info));
  }
}

void PluginRegistry::loadAll() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  while (!pending_.empty()) loadLibrary(pending_.front().first);
}

const std::deque<PluginInfo>& PluginRegistry::plugins() const {
  loadAll();
  return plugins_;
}

const std::vector<LibraryProblem>& PluginRegistry::problems() const {
  loadAll();
  return problems_;
}

std::vector<LibraryProblem> PluginRegistry::problemsSoFar() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return problems_;
}

std::vector<const PluginInfo*> PluginRegistry::plugins(Role role) const {
  loadAll();
  std::vector<const PluginInfo*> out;
  for (const auto& p : plugins_)
    if (p.role == role && !ambiguous_.count({role, p.name})) out.push_back(&p);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->name < b->name; });
  return out;
}

const PluginInfo* PluginRegistry::tryFind(Role role, const std::string& name) const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const auto w = where_.find({role, name});
  if (w != where_.end()) loadLibrary(w->second);  // (a library the index could not name is loaded already)
  if (ambiguous_.count({role, name})) return nullptr;
  for (const auto& p : plugins_)
    if (p.role == role && p.name == name) return &p;
  return nullptr;
}

std::string PluginRegistry::whyMissing(Role role, const std::string& name) const {
  loadAll();
  auto it = ambiguous_.find({role, name});
  if (it != ambiguous_.end()) return std::string("duplicate ") + toString(role) + " '" + name + "': " + it->second;
  // A skipped library named after the plugin (vantage_<role>_<name>.so) most likely held it.
  const std::string stem = std::string("vantage_") + toString(role) + "_" + name;
  for (const auto& pr : problems_)
    if (fs::path(pr.library).stem().string() == stem) return "'" + pr.library + "' was skipped: " + pr.error;
  return "";
}

const PluginInfo& PluginRegistry::find(Role role, const std::string& name) const {
  if (const PluginInfo* p = tryFind(role, name)) return *p;
  std::string avail;
  for (const auto* p : plugins(role)) avail += (avail.empty() ? "" : ", ") + p->name;
  std::string msg =
      std::string("unknown ") + toString(role) + " '" + name + "'; available: " + (avail.empty() ? "(none)" : avail);
  const std::string why = whyMissing(role, name);
  if (!why.empty()) msg += " (" + why + ")";
  if (directories_.empty()) msg += " (no plugin directory found; set VANTAGE_PLUGIN_PATH)";
  throw PluginError(msg);
}

std::vector<const PluginInfo*> PluginRegistry::findAnyRole(const std::string& name) const {
  loadAll();
  std::vector<const PluginInfo*> out;
  for (const auto& p : plugins_)
    if (p.name == name && !ambiguous_.count({p.role, p.name})) out.push_back(&p);
  return out;
}

std::shared_ptr<Plugin> PluginRegistry::instantiate(const PluginInfo& info) const {
  Plugin* raw = nullptr;
  try {
    raw = info.descriptor->create();
  } catch (const std::exception& e) {
    throw PluginError(std::string(toString(info.role)) + " '" + info.name + "' failed to construct: " + e.what());
  }
  raw->type_ = info.name;
  // The deleter holds the library: the object's code is never unloaded before the object dies.
  auto lib = info.handle;
  return std::shared_ptr<Plugin>(raw, [lib](Plugin* p) { delete p; });
}

}  // namespace vantage
