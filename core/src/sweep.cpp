#include "vantage/sweep.hpp"

#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <nlohmann/json.hpp>

#include "vantage/errors.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"
#include "vantage/registry.hpp"
#include "vantage/version.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace vantage {

namespace {

std::string emitFlow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return out;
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
      sweepError(file, kv.first, "unknown key '" + kv.first.as<std::string>() +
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
  if (mode != "grid" && mode != "zip") sweepError(file, root["mode"], "mode = " + mode + ". Violated constraint: one of {grid, zip}");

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
  if (variants.empty()) variants.push_back({"", {}});
  else plan.axes.push_back("variant");
  for (const auto& ax : axes) plan.axes.push_back(ax.first);

  // Combinations of axis values.
  std::vector<std::vector<std::size_t>> combos;
  if (axes.empty()) {
    combos.push_back({});
  } else if (mode == "zip") {
    for (std::size_t i = 0; i < axes.front().second.size(); ++i) combos.push_back(std::vector<std::size_t>(axes.size(), i));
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
        for (const auto& [k, v] : ex) {
          auto it = std::find_if(values.begin(), values.end(), [&](const auto& p) { return p.first == k; });
          all &= it != values.end() && it->second == v;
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
        std::string id = sanitize(key);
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

// --- the database --------------------------------------------------------------------------

namespace {

class Db {
 public:
  explicit Db(const std::string& path) : path_(path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw IoError("cannot open database '" + path + "': " + err());
    sqlite3_busy_timeout(db_, 10000);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
  }
  ~Db() { sqlite3_close(db_); }
  void exec(const std::string& sql) {
    char* msg = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
      const std::string m = msg ? msg : "?";
      sqlite3_free(msg);
      throw IoError("database '" + path_ + "': " + m + " (in: " + sql.substr(0, 80) + ")");
    }
  }
  sqlite3_stmt* prepare(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
      throw IoError("database '" + path_ + "': " + err() + " (in: " + sql.substr(0, 80) + ")");
    return st;
  }
  std::string err() const { return db_ ? sqlite3_errmsg(db_) : "?"; }
  sqlite3* raw() { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// One column per swept key: scorer.type -> ax_scorer_type.
std::string column(const std::string& axis) {
  std::string c = "ax_" + sanitize(axis);
  std::replace(c.begin(), c.end(), '.', '_');
  std::replace(c.begin(), c.end(), '-', '_');
  return c;
}

void createSchema(Db& db, const SweepPlan& plan) {
  db.exec(
      "CREATE TABLE IF NOT EXISTS runs (run_id TEXT PRIMARY KEY, sweep TEXT, variant TEXT, seed INTEGER, params TEXT, "
      "status TEXT, error TEXT, termination TEXT, unknown_initial INTEGER, unknown_final INTEGER, target_cells INTEGER, "
      "coverage REAL, chamfer_m REAL, accuracy_m REAL, completeness_m REAL, views_evaluated INTEGER, "
      "main_clouds INTEGER, help_clouds INTEGER, path_length_m REAL, flight_time_s REAL, wall_s REAL, version TEXT, "
      "finished_at TEXT)");
  db.exec(
      "CREATE TABLE IF NOT EXISTS iterations (run_id TEXT, iteration INTEGER, unknown_before INTEGER, unknown_after "
      "INTEGER, views_evaluated INTEGER, max_score REAL, chosen_score REAL, coverage REAL, path_length_m REAL, "
      "flight_time_s REAL, help_clouds INTEGER, PRIMARY KEY (run_id, iteration))");
  db.exec("CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT)");
  // One column per swept key, added when a sweep brings a new one.
  std::set<std::string> have;
  sqlite3_stmt* st = db.prepare("PRAGMA table_info(runs)");
  while (sqlite3_step(st) == SQLITE_ROW) have.insert(reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
  sqlite3_finalize(st);
  for (const auto& a : plan.axes)
    if (!have.count(column(a))) db.exec("ALTER TABLE runs ADD COLUMN \"" + column(a) + "\" TEXT");
  nlohmann::json axes = plan.axes;
  sqlite3_stmt* ins = db.prepare("INSERT OR REPLACE INTO sweep (key, value) VALUES (?, ?)");
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"name", plan.name}, {"file", plan.file}, {"base", plan.base}, {"axes", axes.dump()},
           {"version", VANTAGE_VERSION_STRING}}) {
    sqlite3_bind_text(ins, 1, k.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ins, 2, v.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_step(ins);
    sqlite3_reset(ins);
  }
  sqlite3_finalize(ins);
}

std::set<std::string> finishedRuns(Db& db, bool retry_failed) {
  std::set<std::string> out;
  sqlite3_stmt* st = db.prepare(retry_failed ? "SELECT run_id FROM runs WHERE status = 'success'"
                                             : "SELECT run_id FROM runs WHERE status IN ('success', 'failed')");
  while (sqlite3_step(st) == SQLITE_ROW) out.insert(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  return out;
}

double num(const nlohmann::json& j, const char* k, double d = -1.0) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : d;
}

// One finished run, in one transaction: its row and its iterations.
void record(Db& db, const SweepPlan& plan, const SweepRun& run, const nlohmann::json& s, const std::string& status,
            const std::string& error, double wall_s) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : run.values) params[k] = v;
  std::string cols = "run_id, sweep, variant, seed, params, status, error, termination, unknown_initial, unknown_final, "
                     "target_cells, coverage, chamfer_m, accuracy_m, completeness_m, views_evaluated, main_clouds, "
                     "help_clouds, path_length_m, flight_time_s, wall_s, version, finished_at";
  std::string marks = "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, datetime('now')";
  for (const auto& [k, v] : run.values) cols += ", \"" + column(k) + "\"", marks += ", ?";
  db.exec("BEGIN IMMEDIATE");
  try {
    sqlite3_stmt* st = db.prepare("INSERT OR REPLACE INTO runs (" + cols + ") VALUES (" + marks + ")");
    int i = 1;
    auto text = [&](const std::string& v) { sqlite3_bind_text(st, i++, v.c_str(), -1, SQLITE_TRANSIENT); };
    auto real = [&](double v) { sqlite3_bind_double(st, i++, v); };
    text(run.id);
    text(plan.name);
    text(run.variant);
    sqlite3_bind_int64(st, i++, static_cast<sqlite3_int64>(run.seed));
    text(params.dump());
    text(status);
    text(error);
    text(s.value("termination", std::string()));
    real(num(s, "unknown_cells_initial"));
    real(num(s, "unknown_cells_final"));
    real(num(s, "target_cells"));
    real(num(s, "surface_coverage"));
    const nlohmann::json model = s.value("model", nlohmann::json::object());
    real(num(model, "chamfer_m"));
    real(num(model, "accuracy_m"));
    real(num(model, "completeness_m"));
    real(num(s, "views_evaluated"));
    real(num(s, "main_clouds"));
    real(num(s, "help_clouds"));
    real(num(s, "path_length_m"));
    real(num(s, "flight_time_s"));
    real(wall_s);
    text(s.value("version", std::string(VANTAGE_VERSION_STRING)));
    for (const auto& [k, v] : run.values) text(v);
    if (sqlite3_step(st) != SQLITE_DONE) throw IoError("cannot record run " + run.id + ": " + db.err());
    sqlite3_finalize(st);
    sqlite3_stmt* del = db.prepare("DELETE FROM iterations WHERE run_id = ?");
    sqlite3_bind_text(del, 1, run.id.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_step(del);
    sqlite3_finalize(del);
    sqlite3_stmt* it = db.prepare(
        "INSERT INTO iterations (run_id, iteration, unknown_before, unknown_after, views_evaluated, max_score, "
        "chosen_score, coverage, path_length_m, flight_time_s, help_clouds) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const auto& row : s.value("iterations", nlohmann::json::array())) {
      sqlite3_bind_text(it, 1, run.id.c_str(), -1, SQLITE_TRANSIENT);
      int c = 2;
      for (const char* k : {"iteration", "unknown_before", "unknown_after", "views_evaluated", "max_score", "chosen_score",
                            "coverage", "path_length_m", "flight_time_s", "help_clouds"})
        sqlite3_bind_double(it, c++, num(row, k));
      sqlite3_step(it);
      sqlite3_reset(it);
    }
    sqlite3_finalize(it);
    db.exec("COMMIT");
  } catch (...) {
    db.exec("ROLLBACK");
    throw;
  }
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

std::string lastLine(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::string clock(double s) {
  char buf[32];
  const long t = long(s);
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& opt) {
  SweepOutcome out;
  ensureDirectory(opt.out_dir);
  ensureDirectory(opt.out_dir + "/runs");
  std::string db_path = opt.out_dir + "/results.sqlite";
  if (opt.shards > 1) {
    ensureDirectory(opt.out_dir + "/shards");
    db_path = opt.out_dir + "/shards/shard-" + std::to_string(opt.shard) + "-of-" + std::to_string(opt.shards) + ".sqlite";
  }
  out.database = db_path;
  Db db(db_path);
  createSchema(db, plan);
  const std::set<std::string> done = finishedRuns(db, opt.retry_failed);
  std::vector<const SweepRun*> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (int(i % std::size_t(opt.shards)) != opt.shard) continue;
    ++out.total;
    if (done.count(plan.runs[i].id)) ++out.skipped;
    else todo.push_back(&plan.runs[i]);
  }
  const int jobs = opt.jobs > 0 ? opt.jobs : hardwareThreads();
  const int threads_per_run = std::max(1, hardwareThreads() / jobs);
  const std::string exe = boost::dll::program_location().string();
  struct Running {
    const SweepRun* run;
    std::chrono::steady_clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  g_stop = 0;
  auto old_int = std::signal(SIGINT, onSignal);
  auto old_term = std::signal(SIGTERM, onSignal);
  const bool tty = ::isatty(2);
  auto progress = [&](bool final) {
    if (opt.quiet) return;
    if (!tty && !final) return;  // a log file gets one line per finished run (below), not a bar
    const std::size_t finished = out.succeeded + out.failed;
    const std::size_t left = todo.size() - finished;
    const double eta = finished ? elapsed() / double(finished) * double(left) : 0.0;
    std::fprintf(stderr, "\r[sweep %s] %zu/%zu done, %zu failed, %zu left (%zu running), %s elapsed, ~%s left%s",
                 plan.name.c_str(), finished + out.skipped, out.total, out.failed, left, running.size(),
                 clock(elapsed()).c_str(), clock(eta).c_str(), final ? "\n" : "   ");
    std::fflush(stderr);
  };
  if (!opt.quiet && out.skipped)
    std::fprintf(stderr, "[sweep %s] %zu of %zu runs already recorded in %s: skipped\n", plan.name.c_str(), out.skipped,
                 out.total, db_path.c_str());
  auto last_report = std::chrono::steady_clock::now();
  while ((next < todo.size() && !g_stop) || !running.empty()) {
    while (!g_stop && next < todo.size() && int(running.size()) < jobs) {
      const SweepRun& run = *todo[next++];
      const std::string dir = opt.out_dir + "/runs/" + run.id;
      ensureDirectory(dir);
      std::vector<std::string> args = {exe, "--log-level", "warn", "run", plan.base, "--out", dir,
                                       "--set", "threads=" + std::to_string(threads_per_run)};
      for (const auto& o : run.overrides) args.push_back("--set"), args.push_back(o.key + "=" + o.value);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      posix_spawn_file_actions_addopen(&fa, 1, (dir + "/stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0) throw Error("cannot start '" + exe + "': " + std::strerror(rc));
      running[pid] = {&run, std::chrono::steady_clock::now()};
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      if (g_stop) {
        for (const auto& [p, r] : running) ::kill(p, SIGTERM);
        while (!running.empty()) {
          const pid_t q = ::waitpid(-1, &status, 0);
          if (q <= 0) break;
          running.erase(q);
        }
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (std::chrono::steady_clock::now() - last_report > std::chrono::seconds(1)) {
        progress(false);
        last_report = std::chrono::steady_clock::now();
      }
      continue;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& run = *it->second.run;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    const std::string dir = opt.out_dir + "/runs/" + run.id;
    nlohmann::json summary = nlohmann::json::object();
    std::string error;
    {
      std::ifstream js(dir + "/summary.json");
      if (js) {
        try {
          summary = nlohmann::json::parse(js);
        } catch (const std::exception& e) {
          error = std::string("unreadable summary.json: ") + e.what();
        }
      }
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && summary.value("status", "") == "success";
    if (!ok && error.empty()) {
      error = summary.value("reason", std::string());
      if (error.empty()) error = lastLine(dir + "/stdout.txt");
      if (WIFSIGNALED(status)) error = "killed by signal " + std::to_string(WTERMSIG(status)) + (error.empty() ? "" : ": " + error);
    }
    if (g_stop && WIFSIGNALED(status)) continue;  // interrupted by us: not a result, rerun later
    record(db, plan, run, summary, ok ? "success" : "failed", ok ? "" : error, wall);
    ok ? ++out.succeeded : ++out.failed;
    if (!tty && !opt.quiet)
      std::fprintf(stderr, "[sweep %s] %s %s in %.1f s (%zu/%zu, %s elapsed)%s%s\n", plan.name.c_str(), run.id.c_str(),
                   ok ? "done" : "FAILED", wall, out.succeeded + out.failed + out.skipped, out.total,
                   clock(elapsed()).c_str(), ok ? "" : ": ", ok ? "" : error.c_str());
    progress(false);
  }
  out.interrupted = g_stop != 0;
  progress(true);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  return out;
}

std::string writeSlurmScript(const SweepPlan& plan, const std::string& out_dir, int shards, int cpus) {
  ensureDirectory(out_dir + "/slurm");
  const std::string path = out_dir + "/slurm/sweep.sbatch";
  const std::string exe = boost::dll::program_location().string();
  const std::string file = fs::absolute(plan.file).string(), dir = fs::absolute(out_dir).string();
  writeFileAtomically(path, [&](std::ostream& o) {
    o << "#!/bin/bash\n"
      << "# Written by vantage " << VANTAGE_VERSION_STRING << " for the sweep '" << plan.name << "' ("
      << plan.runs.size() << " runs in " << shards << " shards).\n"
      << "# Each array task runs one shard into its own SQLite file; `vantage report " << dir << "` merges them.\n"
      << "#SBATCH --job-name=vantage-" << sanitize(plan.name) << "\n"
      << "#SBATCH --array=0-" << shards - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << cpus << "\n"
      << "#SBATCH --output=" << dir << "/slurm/%A_%a.out\n"
      << "set -euo pipefail\n"
      << "exec \"" << exe << "\" sweep \"" << file << "\" --out \"" << dir << "\" --shard \"${SLURM_ARRAY_TASK_ID}/"
      << shards << "\" --jobs " << cpus << " --quiet\n";
  });
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return path;
}

}  // namespace vantage
