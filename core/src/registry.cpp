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
    for (const auto& f : files) scanLibrary(f);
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

void PluginRegistry::scanLibrary(const std::string& file) {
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
    const PluginInfo* other = nullptr;
    for (const auto& p : plugins_)
      if (p.role == d->role && p.name == d->name) other = &p;
    if (other) {
      const std::string both = "defined in '" + other->library + "' and in '" + file + "'";
      ambiguous_[key] = both;
      problem(std::string("duplicate ") + toString(d->role) + " '" + d->name + "': " + both +
              "; remove one from the plugin path");
      continue;
    }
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

std::vector<const PluginInfo*> PluginRegistry::plugins(Role role) const {
  std::vector<const PluginInfo*> out;
  for (const auto& p : plugins_)
    if (p.role == role && !ambiguous_.count({role, p.name})) out.push_back(&p);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->name < b->name; });
  return out;
}

const PluginInfo* PluginRegistry::tryFind(Role role, const std::string& name) const {
  if (ambiguous_.count({role, name})) return nullptr;
  for (const auto& p : plugins_)
    if (p.role == role && p.name == name) return &p;
  return nullptr;
}

std::string PluginRegistry::whyMissing(Role role, const std::string& name) const {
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
