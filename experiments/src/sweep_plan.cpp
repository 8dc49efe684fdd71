#include "vantage/experiments/sweep_plan.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/registry.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

std::string fileSafe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return out;
}

namespace {

std::string emitFlow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string fnvHex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08llx", static_cast<unsigned long long>(h & 0xffffffffULL));
  return buf;
}

[[noreturn]] void sweepError(const std::string& file, const YAML::Node& n, const std::string& what) {
  const YAML::Mark m = n.Mark();
  throw ConfigError(file + (m.is_null() ? "" : ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1)) +
                    ": " + what);
}

}  // namespace

SweepPlan loadSweep(const std::string& file, const PluginRegistry& registry) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot open sweep file (no such file or not readable)");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(file + ": a sweep file is a mapping (base, axes, seeds, ...)");
  static const std::set<std::string> known = {"name", "base", "set", "seeds", "mode", "axes", "variants", "exclude"};
  for (const auto& kv : root)
    if (!known.count(kv.first.as<std::string>()))
      sweepError(file, kv.first,
                 "unknown key '" + kv.first.as<std::string>() +
                     "' (a sweep accepts: name, base, set, seeds, mode, axes, variants, exclude)");
  SweepPlan plan;
  plan.file = file;
  plan.name = root["name"] ? root["name"].as<std::string>() : fs::path(file).stem().string();
  if (!root["base"] || !root["base"].IsScalar()) throw ConfigError(file + ": 'base' (the mission config) is required");
  fs::path base = root["base"].as<std::string>();
  if (base.is_relative()) base = fs::path(file).parent_path() / base;
  plan.base = base.lexically_normal().string();

  std::vector<Override> fixed;
  if (const YAML::Node s = root["set"]) {
    if (!s.IsMap()) sweepError(file, s, "'set' must map dotted keys to values");
    for (const auto& kv : s) fixed.push_back({kv.first.as<std::string>(), emitFlow(kv.second)});
  }
  std::vector<std::uint64_t> seeds;
  if (const YAML::Node s = root["seeds"]) {
    if (s.IsSequence()) {
      for (const auto& v : s) seeds.push_back(v.as<std::uint64_t>());
    } else if (s.IsMap() && s["count"]) {
      const std::uint64_t start = s["start"] ? s["start"].as<std::uint64_t>() : 1;
      for (std::uint64_t k = 0; k < s["count"].as<std::uint64_t>(); ++k) seeds.push_back(start + k);
    } else {
      sweepError(file, s, "'seeds' is a list of seeds or {count: N, start: S}");
    }
  }
  if (seeds.empty()) seeds.push_back(1);
  const std::string mode = root["mode"] ? root["mode"].as<std::string>() : "grid";
  if (mode != "grid" && mode != "zip")
    sweepError(file, root["mode"], "mode = " + mode + ". Violated constraint: one of {grid, zip}");

  // Axes: dotted key -> list of values.
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  if (const YAML::Node a = root["axes"]) {
    if (!a.IsMap()) sweepError(file, a, "'axes' must map dotted keys to lists of values");
    for (const auto& kv : a) {
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        sweepError(file, kv.second, "axis '" + kv.first.as<std::string>() + "' needs a non-empty list of values");
      std::vector<std::string> vals;
      for (const auto& v : kv.second) vals.push_back(emitFlow(v));
      axes.emplace_back(kv.first.as<std::string>(), vals);
    }
  }
  if (mode == "zip")
    for (const auto& ax : axes)
      if (ax.second.size() != axes.front().second.size())
        throw ConfigError(file + ": mode zip needs axes of equal length ('" + axes.front().first + "' has " +
                          std::to_string(axes.front().second.size()) + ", '" + ax.first + "' " +
                          std::to_string(ax.second.size()) + ")");
  struct Variant {
    std::string name;
    std::vector<Override> set;
  };
  std::vector<Variant> variants;
  if (const YAML::Node v = root["variants"]) {
    if (!v.IsSequence()) sweepError(file, v, "'variants' is a list of {name, set}");
    for (const auto& item : v) {
      if (!item["name"]) sweepError(file, item, "a variant needs a name");
      Variant var{item["name"].as<std::string>(), {}};
      if (item["set"])
        for (const auto& kv : item["set"]) var.set.push_back({kv.first.as<std::string>(), emitFlow(kv.second)});
      variants.push_back(var);
    }
  }
  if (variants.empty())
    variants.push_back({"", {}});
  else
    plan.axes.push_back("variant");
  for (const auto& ax : axes) plan.axes.push_back(ax.first);

  // Combinations of axis values.
  std::vector<std::vector<std::size_t>> combos;
  if (axes.empty()) {
    combos.push_back({});
  } else if (mode == "zip") {
    for (std::size_t i = 0; i < axes.front().second.size(); ++i)
      combos.push_back(std::vector<std::size_t>(axes.size(), i));
  } else {
    // Odometer order: the last axis varies fastest.
    std::vector<std::size_t> idx(axes.size(), 0);
    for (bool more = true; more;) {
      combos.push_back(idx);
      more = false;
      for (std::size_t a = axes.size(); a-- > 0;) {
        if (++idx[a] < axes[a].second.size()) {
          more = true;
          break;
        }
        idx[a] = 0;
      }
    }
  }
  std::vector<std::map<std::string, std::string>> excludes;
  if (const YAML::Node ex = root["exclude"]) {
    if (!ex.IsSequence()) sweepError(file, ex, "'exclude' is a list of {key: value} filters");
    for (const auto& f : ex) {
      std::map<std::string, std::string> m;
      for (const auto& kv : f) {
        const std::string k = kv.first.as<std::string>();
        if (std::find(plan.axes.begin(), plan.axes.end(), k) == plan.axes.end())
          sweepError(file, kv.first, "exclude names '" + k + "', which is not an axis");
        m[k] = emitFlow(kv.second);
      }
      excludes.push_back(m);
    }
  }

  std::ifstream in(plan.base);
  if (!in) throw ConfigError(file + ": base config '" + plan.base + "' cannot be opened");
  std::stringstream base_text;
  base_text << in.rdbuf();
  std::set<std::string> ids;
  for (const auto& var : variants)
    for (const auto& combo : combos) {
      std::vector<std::pair<std::string, std::string>> values;
      if (!var.name.empty()) values.emplace_back("variant", var.name);
      for (std::size_t a = 0; a < axes.size(); ++a) values.emplace_back(axes[a].first, axes[a].second[combo[a]]);
      bool excluded = false;
      for (const auto& ex : excludes) {
        bool all = true;
        for (const auto& kv : ex) {
          auto it = std::find_if(values.begin(), values.end(), [&](const auto& p) { return p.first == kv.first; });
          all &= it != values.end() && it->second == kv.second;
        }
        excluded |= all;
      }
      if (excluded) continue;
      for (std::uint64_t seed : seeds) {
        SweepRun run;
        run.variant = var.name;
        run.seed = seed;
        run.values = values;
        run.overrides = fixed;
        run.overrides.insert(run.overrides.end(), var.set.begin(), var.set.end());
        std::string key;
        for (const auto& [k, v] : values) {
          Role role;
          if (k.size() > 5 && k.compare(k.size() - 5, 5, ".type") == 0 && parseRole(k.substr(0, k.size() - 5), role)) {
            // Swapping a role's plugin replaces its whole block: the base's parameters belong to
            // the base's plugin. It goes first, so that `set` and variants can still tune it.
            run.overrides.insert(run.overrides.begin(), {k.substr(0, k.size() - 5), "{type: " + v + "}"});
          } else if (k != "variant") {
            run.overrides.push_back({k, v});  // a variant's keys came with its `set`
          }
          key += (key.empty() ? "" : "__") + (k == "variant" ? v : k + "=" + v);
        }
        run.overrides.push_back({"seed", std::to_string(seed)});
        key += (key.empty() ? "" : "__") + std::string("seed=") + std::to_string(seed);
        std::string id = fileSafe(key);
        if (id.size() > 100) id = id.substr(0, 100);
        run.id = id + "-" + fnvHex(key);
        if (!ids.insert(run.id).second) throw ConfigError(file + ": two runs share the id '" + run.id + "'");
        // Every run is validated before the first one starts.
        try {
          parseConfig(base_text.str(), plan.base, registry, run.overrides);
        } catch (const ConfigError& e) {
          throw ConfigError(file + ": run '" + run.id + "': " + e.what());
        }
        plan.runs.push_back(std::move(run));
      }
    }
  if (plan.runs.empty()) throw ConfigError(file + ": the sweep expands to no run (every combination excluded?)");
  return plan;
}

}  // namespace vantage::experiments
