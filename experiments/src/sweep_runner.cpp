#include "vantage/experiments/sweep_runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "vantage/errors.hpp"
#include "vantage/experiments/sweep_database.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

namespace {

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

// One sweep process per database: an exclusive lock on <database>.lock, held for the process's
// life (the kernel releases it when the process dies, also by kill -9). Shards have their own
// databases, so the array tasks of one sweep run side by side.
class SweepLock {
 public:
  explicit SweepLock(const std::string& db_path) : path_(db_path + ".lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError("cannot create the sweep lock '" + path_ + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      throw ConfigError("another vantage sweep" + (n > 0 ? " (pid " + std::string(pid) + ")" : std::string()) +
                        " is running on '" + db_path +
                        "'; wait for it to finish, or stop it, before starting this one");
    }
    const std::string me = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
      // The pid is only for the message above; the lock holds without it.
    }
  }
  ~SweepLock() { ::close(fd_); }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// A child `vantage run` that dies with the sweep: PR_SET_PDEATHSIG kills it when the sweep
// process ends (kill -9 included), so a resumed sweep never shares a run folder with an orphan.
pid_t spawnChild(const std::string& exe, std::vector<std::string> args, std::vector<std::string> env,
                 const std::string& output) {
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start '" + exe + "': " + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the sweep died before the line above
    const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execve(exe.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}

// The keys a run's modeller alone reads: runs that differ only in these share a flight.
bool isModelerKey(const std::string& key) { return key == "modeler" || key.rfind("modeler.", 0) == 0; }

bool interruptedExit(int status) {
  return WIFSIGNALED(status) || (WIFEXITED(status) && (WEXITSTATUS(status) == 130 || WEXITSTATUS(status) == 143));
}

}  // namespace

std::vector<std::string> childEnvironment(const char* const* env) {
  // A mission allocates and frees its large buffers (the snapshot, the clouds, the octree's
  // nodes) step after step: on 4 KiB pages the kernel faults each one in anew, and the octree's
  // and the k-d trees' pointers miss the TLB. On huge pages the reproduction's runs spent 10 %
  // fewer user and 39 % fewer system seconds.
  constexpr const char* kKey = "GLIBC_TUNABLES=";
  constexpr const char* kHugePages = "glibc.malloc.hugetlb=1";
  std::vector<std::string> out;
  bool have = false;
  for (; env && *env; ++env) {
    std::string e = *env;
    if (e.rfind(kKey, 0) == 0) {
      have = true;
      if (e.find("glibc.malloc.hugetlb=") == std::string::npos)
        e += (e.size() > std::strlen(kKey) ? ":" : "") + std::string(kHugePages);
    }
    out.push_back(std::move(e));
  }
  if (!have) out.push_back(kKey + std::string(kHugePages));
  return out;
}

std::vector<SweepFlight> flightsOf(const std::vector<const SweepRun*>& runs) {
  std::vector<SweepFlight> flights;
  std::map<std::string, std::size_t> by_flight;
  for (const SweepRun* run : runs) {
    SweepFlight f;
    std::string key;
    for (const Override& o : run->overrides)
      if (!isModelerKey(o.key)) f.flight.push_back(o), key += o.key + "=" + o.value + "\n";
    const auto [it, fresh] = by_flight.emplace(key, flights.size());
    if (fresh) flights.push_back(std::move(f));
    flights[it->second].runs.push_back(run);
  }
  return flights;
}

namespace {
// One sweep of a pool: its database (locked for the pool's life), its outcome and the flights
// it still has to fly.
struct PoolSweep {
  const SweepPlan* plan = nullptr;
  const SweepOptions* opt = nullptr;
  std::unique_ptr<SweepLock> lock;
  std::unique_ptr<SweepDatabase> db;
  SweepOutcome out;
  std::vector<const SweepRun*> todo;
  std::vector<std::string> changed;
  std::vector<SweepFlight> groups;
  std::size_t flights_left = 0;  // queued or in flight
};

// Opens the sweep's database and finds what is left to run (refusing runs recorded with another
// config unless rerun_changed).
void preparePoolSweep(PoolSweep& s) {
  const SweepPlan& plan = *s.plan;
  const SweepOptions& opt = *s.opt;
  ensureDirectory(opt.out_dir);
  ensureDirectory(opt.out_dir + "/runs");
  std::string db_path = opt.out_dir + "/results.sqlite";
  if (opt.shards > 1) {
    ensureDirectory(opt.out_dir + "/shards");
    db_path =
        opt.out_dir + "/shards/shard-" + std::to_string(opt.shard) + "-of-" + std::to_string(opt.shards) + ".sqlite";
  }
  s.out.database = db_path;
  s.lock = std::make_unique<SweepLock>(db_path);
  s.db = std::make_unique<SweepDatabase>(db_path, plan);
  const std::map<std::string, std::string> done = s.db->finishedRuns(opt.retry_failed);
  // A shard takes whole flights (every shards-th), so that the runs of one still share it; where
  // every run is its own flight, every shards-th run.
  std::vector<char> mine(plan.runs.size(), 0);
  {
    std::vector<const SweepRun*> all;
    for (const SweepRun& run : plan.runs) all.push_back(&run);
    const std::vector<SweepFlight> flights = flightsOf(all);
    for (std::size_t f = 0; f < flights.size(); ++f)
      if (int(f % std::size_t(opt.shards)) == opt.shard)
        for (const SweepRun* run : flights[f].runs) mine[std::size_t(run - plan.runs.data())] = 1;
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!mine[i]) continue;
    const SweepRun& run = plan.runs[i];
    ++s.out.total;
    auto it = done.find(run.id);
    if (it == done.end()) {
      s.todo.push_back(&run);
    } else if (it->second != run.config_hash) {
      s.changed.push_back(run.id);
      s.todo.push_back(&run);
    } else {
      ++s.out.skipped;
    }
  }
  // A run recorded from another sweep file, base config or Vantage version is not this run.
  if (!s.changed.empty() && !opt.rerun_changed) {
    std::string list;
    for (std::size_t k = 0; k < s.changed.size() && k < 3; ++k) list += (k ? ", " : "") + s.changed[k];
    throw ConfigError(std::to_string(s.changed.size()) + " run(s) in '" + db_path +
                      "' were recorded with another config or Vantage version (" + list +
                      (s.changed.size() > 3 ? ", ..." : "") +
                      "): the sweep file, its base config or Vantage changed since. Use a new --out, or add "
                      "--rerun-changed to run them again");
  }
  // One child per flight: it flies once and models the flight with each of its runs' modellers
  // (`vantage run --variant`), the same numbers as a child each.
  s.groups = flightsOf(s.todo);
  s.flights_left = s.groups.size();
}
}  // namespace

SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& opt) { return runSweeps({plan}, {opt}).front(); }

std::vector<SweepOutcome> runSweeps(const std::vector<SweepPlan>& plans, const std::vector<SweepOptions>& options) {
  if (plans.size() != options.size() || plans.empty())
    throw std::invalid_argument("runSweeps: one SweepOptions per plan, at least one plan");
  for (std::size_t i = 0; i < plans.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (fs::weakly_canonical(options[i].out_dir) == fs::weakly_canonical(options[j].out_dir))
        throw ConfigError("sweeps '" + plans[j].name + "' and '" + plans[i].name + "' would both write to '" +
                          options[i].out_dir + "': each sweep needs a folder of its own");
  // Every database is opened (and every refusal made) before any run starts.
  std::vector<PoolSweep> sweeps(plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    sweeps[i].plan = &plans[i];
    sweeps[i].opt = &options[i];
    preparePoolSweep(sweeps[i]);
  }
  // One queue of flights, sweep after sweep: the cores a sweep's last runs leave idle go to the
  // next sweep's first ones.
  struct Queued {
    PoolSweep* sweep;
    const SweepFlight* group;
  };
  std::vector<Queued> queue;
  for (PoolSweep& s : sweeps)
    for (const SweepFlight& g : s.groups) queue.push_back({&s, &g});
  const SweepOptions& first_opt = options.front();
  const int jobs = first_opt.jobs > 0 ? first_opt.jobs : hardwareThreads();
  const bool quiet = first_opt.quiet;
  const int threads_per_run = std::max(1, hardwareThreads() / jobs);
  const std::string exe = first_opt.program.empty() ? boost::dll::program_location().string() : first_opt.program;
  const std::vector<std::string> env = childEnvironment(environ);
  const std::string label = sweeps.size() == 1 ? plans.front().name : std::to_string(sweeps.size()) + " sweeps";
  std::size_t pool_total = 0, pool_todo = 0, pool_skipped = 0;
  for (const PoolSweep& s : sweeps)
    pool_total += s.out.total, pool_todo += s.todo.size(), pool_skipped += s.out.skipped;
  struct Running {
    const Queued* item;              // a flight's child, or
    PoolSweep* report_of = nullptr;  // a sweep's report
    std::string output;              // the child's stdout and stderr
    std::chrono::steady_clock::time_point start;
  };
  // Reports start before the next flight: a sweep's results are complete the moment its last run
  // is recorded. A sweep with nothing left to run is reported at once.
  std::vector<PoolSweep*> reports_due;
  for (PoolSweep& s : sweeps)
    if (s.opt->report && s.flights_left == 0) reports_due.push_back(&s);
  std::map<pid_t, Running> running;
  std::size_t running_runs = 0, finished = 0, failed = 0;
  std::size_t next = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  g_stop = 0;
  auto old_int = std::signal(SIGINT, onSignal);
  auto old_term = std::signal(SIGTERM, onSignal);
  const bool tty = ::isatty(2);
  auto progress = [&](bool final) {
    if (quiet) return;
    if (!tty && !final) return;  // a log file gets one line per finished run (below), not a bar
    const std::size_t left = pool_todo - finished;
    const double eta = finished ? elapsed() / double(finished) * double(left) : 0.0;
    std::fprintf(stderr, "\r[sweep %s] %zu/%zu done, %zu failed, %zu left (%zu running), %s elapsed, ~%s left%s",
                 label.c_str(), finished + pool_skipped, pool_total, failed, left, running_runs,
                 clock(elapsed()).c_str(), clock(eta).c_str(), final ? "\n" : "   ");
    std::fflush(stderr);
  };
  for (const PoolSweep& s : sweeps) {
    if (!quiet && s.out.skipped)
      std::fprintf(stderr, "[sweep %s] %zu of %zu runs already recorded in %s: skipped\n", s.plan->name.c_str(),
                   s.out.skipped, s.out.total, s.out.database.c_str());
    if (!quiet && !s.changed.empty())
      std::fprintf(stderr, "[sweep %s] %zu run(s) recorded with another config: running them again\n",
                   s.plan->name.c_str(), s.changed.size());
  }
  auto last_report = std::chrono::steady_clock::now();
  auto finish = [&](pid_t pid, int status) {
    auto it = running.find(pid);
    if (it == running.end()) return;
    const Running child = it->second;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - child.start).count();
    running.erase(it);
    if (child.report_of) {
      SweepOutcome& o = child.report_of->out;
      o.reported = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (!o.reported && !interruptedExit(status)) {
        o.report_error = lastLine(child.output);
        std::fprintf(stderr, "[sweep %s] the report failed: %s (see %s)\n", child.report_of->plan->name.c_str(),
                     o.report_error.c_str(), child.output.c_str());
      }
      return;
    }
    PoolSweep& sweep = *child.item->sweep;
    const SweepFlight& group = *child.item->group;
    running_runs -= group.runs.size();
    if (--sweep.flights_left == 0 && sweep.opt->report && !g_stop) reports_due.push_back(&sweep);
    // Interrupted (by us, or by a signal to the child): not a result; the next sweep reruns it.
    if (interruptedExit(status)) return;
    const bool shared = group.runs.size() > 1;
    for (const SweepRun* r : group.runs) {
      const SweepRun& run = *r;
      const std::string dir = sweep.opt->out_dir + "/runs/" + run.id;
      std::string summary_text, error;
      {
        std::ifstream js(dir + "/summary.json");
        std::stringstream ss;
        if (js) ss << js.rdbuf();
        summary_text = ss.str();
      }
      bool process_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      // A child of several runs fails when one of them does; each run's summary says which.
      if (shared && WIFEXITED(status) && !summary_text.empty()) process_ok = true;
      if (!process_ok) error = lastLine(child.output);
      const bool ok = sweep.db->record(*sweep.plan, run, summary_text, process_ok, error, wall, &error) == "success";
      ok ? ++sweep.out.succeeded : ++sweep.out.failed;
      ++finished;
      if (!ok) ++failed;
      if (!tty && !quiet)
        std::fprintf(stderr, "[sweep %s] %s %s in %.1f s%s (%zu/%zu, %s elapsed)%s%s\n", sweep.plan->name.c_str(),
                     run.id.c_str(), ok ? "done" : "FAILED", wall,
                     shared ? (", one flight for " + std::to_string(group.runs.size()) + " runs").c_str() : "",
                     sweep.out.succeeded + sweep.out.failed + sweep.out.skipped, sweep.out.total,
                     clock(elapsed()).c_str(), ok ? "" : ": ", ok ? "" : error.c_str());
    }
    progress(false);
  };
  while (((next < queue.size() || !reports_due.empty()) && !g_stop) || !running.empty()) {
    while (!g_stop && !reports_due.empty() && int(running.size()) < jobs) {
      PoolSweep* s = reports_due.front();
      reports_due.erase(reports_due.begin());
      const std::string output = s->opt->out_dir + "/report.out";
      Running r{nullptr, s, output, std::chrono::steady_clock::now()};
      running[spawnChild(exe, {exe, "--log-level", "warn", "report", s->opt->out_dir}, env, output)] = r;
    }
    while (!g_stop && next < queue.size() && int(running.size()) < jobs) {
      // The last children to start get the cores the others no longer need: a sweep of five runs
      // on two cores gives its fifth both (a run's results do not depend on its thread count).
      const int threads = std::max(threads_per_run, hardwareThreads() / int(queue.size() - next));
      const Queued& item = queue[next++];
      const SweepFlight& group = *item.group;
      const SweepPlan& plan = *item.sweep->plan;
      const std::string& out_dir = item.sweep->opt->out_dir;
      // The run folders belong to the sweep: a previous attempt's files go before a new one.
      for (const SweepRun* run : group.runs) {
        const std::string dir = out_dir + "/runs/" + run->id;
        std::error_code ec;
        fs::remove_all(dir, ec);
        if (ec) throw IoError("cannot clear '" + dir + "': " + ec.message());
      }
      const std::string first = out_dir + "/runs/" + group.runs.front()->id;
      std::vector<std::string> args = {exe, "--log-level", "warn", "run", plan.base};
      if (group.runs.size() == 1) args.insert(args.end(), {"--out", first});
      args.insert(args.end(), {"--set", "threads=" + std::to_string(threads)});
      if (group.runs.size() == 1) {
        for (const auto& o : group.runs.front()->overrides)
          args.push_back("--set"), args.push_back(o.key + "=" + o.value);
      } else {
        for (const auto& o : group.flight) args.push_back("--set"), args.push_back(o.key + "=" + o.value);
        for (const SweepRun* run : group.runs) {
          args.push_back("--variant"), args.push_back(out_dir + "/runs/" + run->id);
          for (const auto& o : run->overrides)
            if (isModelerKey(o.key)) args.push_back("--variant-set"), args.push_back(o.key + "=" + o.value);
        }
      }
      running[spawnChild(exe, args, env, first + ".out")] = {&item, nullptr, first + ".out",
                                                             std::chrono::steady_clock::now()};
      running_runs += group.runs.size();
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      finish(pid, status);
      continue;
    }
    if (g_stop) {
      // Children stop at their next safe point and write what they have; after 10 s they are
      // stopped hard.
      for (const auto& kv : running) ::kill(kv.first, SIGTERM);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (!running.empty()) {
        const pid_t q = ::waitpid(-1, &status, WNOHANG);
        if (q > 0) {
          finish(q, status);
          continue;
        }
        if (std::chrono::steady_clock::now() > deadline)
          for (const auto& kv : running) ::kill(kv.first, SIGKILL);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      break;
    }
    // Short: a finished run's cores stay idle until the next is started.
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (std::chrono::steady_clock::now() - last_report > std::chrono::seconds(1)) {
      progress(false);
      last_report = std::chrono::steady_clock::now();
    }
  }
  progress(true);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  std::vector<SweepOutcome> outcomes;
  for (PoolSweep& s : sweeps) {
    s.out.interrupted = g_stop != 0;
    outcomes.push_back(s.out);
  }
  return outcomes;
}

}  // namespace vantage::experiments
