#include "vantage/experiments/sweep_plan.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "vantage/errors.hpp"
#include "vantage/mission.hpp"
#include "vantage/registry.hpp"
#include "vantage/version.hpp"
#include "vantage/yaml_file.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

std::string fileSafe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return out;
}

std::string fnv1aHex(const std::string& s, int hex_digits) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string(buf + 16 - hex_digits);
}

namespace {

std::string emitFlow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

[[noreturn]] void sweepError(const std::string& file, const YAML::Node& n, const std::string& what) {
  const YAML::Mark m = n.Mark();
  throw ConfigError(file + (m.is_null() ? "" : ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1)) +
                    ": " + what);
}

std::string scalar(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) sweepError(file, n, "'" + key + "' must be a single value");
  return n.Scalar();
}

std::uint64_t count(const std::string& file, const YAML::Node& n, const std::string& key, std::uint64_t lo) {
  const std::string t = n.IsScalar() ? n.Scalar() : "";
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 18)
    sweepError(file, n,
               key + " = " + (n.IsScalar() ? "'" + t + "'" : std::string("a collection")) +
                   ": expected a non-negative integer");
  const std::uint64_t v = std::stoull(t);
  if (v < lo) sweepError(file, n, key + " = " + t + ". Violated constraint: >= " + std::to_string(lo));
  return v;
}

void onlyKeys(const std::string& file, const YAML::Node& n, const std::set<std::string>& keys,
              const std::string& what) {
  std::string all;
  for (const auto& k : keys) all += (all.empty() ? "" : ", ") + k;
  for (const auto& kv : n)
    if (!keys.count(kv.first.as<std::string>()))
      sweepError(file, kv.first,
                 "unknown key '" + kv.first.as<std::string>() + "' (" + what + " accepts: " + all + ")");
}

std::vector<Override> setOf(const std::string& file, const YAML::Node& s, const std::string& what) {
  if (!s.IsMap()) sweepError(file, s, what + " must map dotted keys to values");
  std::vector<Override> out;
  for (const auto& kv : s) out.push_back({kv.first.as<std::string>(), emitFlow(kv.second)});
  return out;
}

}  // namespace

SweepPlan loadSweep(const std::string& file, const PluginRegistry& registry, const SweepLoadOptions& options) {
  const YAML::Node root = loadYamlFile(file, "sweep file");
  if (!root.IsMap()) throw ConfigError(file + ": a sweep file is a mapping (base, axes, seeds, ...)");
  onlyKeys(file, root, {"name", "base", "set", "seeds", "mode", "axes", "variants", "exclude", "max_runs"}, "a sweep");
  SweepPlan plan;
  plan.file = file;
  plan.name = root["name"] ? scalar(file, root["name"], "name") : fs::path(file).stem().string();
  if (!isFileSafeName(plan.name))
    sweepError(file, root["name"] ? root["name"] : root,
               "name = '" + plan.name + "': a sweep's name must be a file name (letters, digits, '.', '-', '_')");
  if (!root["base"]) throw ConfigError(file + ": 'base' (the mission config) is required");
  fs::path base = scalar(file, root["base"], "base");
  if (base.is_relative()) base = fs::path(file).parent_path() / base;
  plan.base = base.lexically_normal().string();
  std::uint64_t max_runs = root["max_runs"] ? count(file, root["max_runs"], "max_runs", 1) : 100000;
  if (options.max_runs_cap > 0) max_runs = std::min(max_runs, options.max_runs_cap);

  std::vector<Override> fixed;
  if (const YAML::Node s = root["set"]) fixed = setOf(file, s, "'set'");

  std::vector<std::uint64_t> seeds;
  if (const YAML::Node s = root["seeds"]) {
    if (s.IsSequence()) {
      if (s.size() == 0) sweepError(file, s, "seeds = []: give at least one seed (or leave 'seeds' out for seed 1)");
      if (s.size() > max_runs) sweepError(file, s, std::to_string(s.size()) + " seeds: more than max_runs");
      std::set<std::uint64_t> unique;
      for (std::size_t i = 0; i < s.size(); ++i) {
        seeds.push_back(count(file, s[i], "seeds[" + std::to_string(i) + "]", 0));
        if (!unique.insert(seeds.back()).second)
          sweepError(file, s[i], "seed " + std::to_string(seeds.back()) + " is listed twice");
      }
    } else if (s.IsMap()) {
      onlyKeys(file, s, {"count", "start"}, "seeds");
      if (!s["count"]) sweepError(file, s, "seeds: {count: N, start: S} needs a count");
      const std::uint64_t n = count(file, s["count"], "seeds.count", 1);
      if (n > max_runs)
        sweepError(file, s["count"],
                   "seeds.count = " + std::to_string(n) + ": more than max_runs = " + std::to_string(max_runs) +
                       " runs (raise max_runs to mean it)");
      const std::uint64_t start = s["start"] ? count(file, s["start"], "seeds.start", 0) : 1;
      for (std::uint64_t k = 0; k < n; ++k) seeds.push_back(start + k);
    } else {
      sweepError(file, s, "'seeds' is a list of seeds or {count: N, start: S}");
    }
  }
  if (seeds.empty()) seeds.push_back(1);
  const std::string mode = root["mode"] ? scalar(file, root["mode"], "mode") : "grid";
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
    std::set<std::string> names;
    for (const auto& item : v) {
      if (!item.IsMap()) sweepError(file, item, "a variant is a mapping {name, set}");
      onlyKeys(file, item, {"name", "set"}, "a variant");
      if (!item["name"]) sweepError(file, item, "a variant needs a name");
      Variant var{scalar(file, item["name"], "variants.name"), {}};
      if (!names.insert(var.name).second) sweepError(file, item["name"], "two variants are named '" + var.name + "'");
      if (item["set"]) var.set = setOf(file, item["set"], "a variant's 'set'");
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
    double product = 1;
    for (const auto& ax : axes) product *= double(ax.second.size());
    if (product * double(variants.size()) * double(seeds.size()) > double(max_runs))
      throw ConfigError(file + ": the axes, variants and seeds make " + std::to_string((unsigned long long)product) +
                        " x " + std::to_string(variants.size()) + " x " + std::to_string(seeds.size()) +
                        " runs, more than max_runs = " + std::to_string(max_runs) + "; add 'max_runs' to mean it");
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
  const double expected = double(variants.size()) * double(combos.size()) * double(seeds.size());
  if (expected > double(max_runs))
    throw ConfigError(file + ": the sweep expands to " + std::to_string((unsigned long long)expected) +
                      " runs, more than max_runs = " + std::to_string(max_runs) + "; add 'max_runs' to mean it");
  std::vector<std::map<std::string, std::string>> excludes;
  if (const YAML::Node ex = root["exclude"]) {
    if (!ex.IsSequence()) sweepError(file, ex, "'exclude' is a list of {key: value} filters");
    for (const auto& f : ex) {
      if (!f.IsMap()) sweepError(file, f, "an exclude filter is a mapping {axis: value, ...}");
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

  MissionCheck check;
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
            // the base's plugin; `set` and variants can still tune it (blocks apply first).
            run.overrides.push_back({k.substr(0, k.size() - 5), "{type: " + v + "}"});
          } else if (k != "variant") {
            run.overrides.push_back({k, v});  // a variant's keys came with its `set`
          }
          key += (key.empty() ? "" : "__") + (k == "variant" ? v : k + "=" + v);
        }
        run.overrides.push_back({"seed", std::to_string(seed)});
        key += (key.empty() ? "" : "__") + std::string("seed=") + std::to_string(seed);
        std::string id = fileSafe(key);
        if (id.size() > 100) id = id.substr(0, 100);
        run.id = id + "-" + fnv1aHex(key, 8);
        if (!ids.insert(run.id).second) throw ConfigError(file + ": two runs share the id '" + run.id + "'");
        // Every run is validated (its scene and meshes loaded, its plugins configured) before the
        // first one starts; its resolved config and the version key what the database records.
        try {
          const MissionConfig cfg = loadConfig(plan.base, registry, run.overrides);
          if (options.check_missions) check.check(cfg, registry);
          YAML::Emitter e;
          e << cfg.resolved();
          run.config_hash = fnv1aHex(std::string(e.c_str()) + "\nvantage " + VANTAGE_VERSION_STRING, 16);
        } catch (const Error& e) {
          throw ConfigError(file + ": run '" + run.id + "': " + e.what());
        }
        plan.runs.push_back(std::move(run));
      }
    }
  if (plan.runs.empty()) throw ConfigError(file + ": the sweep expands to no run (every combination excluded?)");
  return plan;
}

}  // namespace vantage::experiments
