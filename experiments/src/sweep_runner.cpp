#include "vantage/experiments/sweep_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "vantage/errors.hpp"
#include "vantage/experiments/sweep_database.hpp"
#include "vantage/io.hpp"
#include "vantage/parallel.hpp"

extern char** environ;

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

}  // namespace

SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& opt) {
  SweepOutcome out;
  ensureDirectory(opt.out_dir);
  ensureDirectory(opt.out_dir + "/runs");
  std::string db_path = opt.out_dir + "/results.sqlite";
  if (opt.shards > 1) {
    ensureDirectory(opt.out_dir + "/shards");
    db_path =
        opt.out_dir + "/shards/shard-" + std::to_string(opt.shard) + "-of-" + std::to_string(opt.shards) + ".sqlite";
  }
  out.database = db_path;
  SweepDatabase db(db_path, plan);
  const std::set<std::string> done = db.finishedRuns(opt.retry_failed);
  std::vector<const SweepRun*> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (int(i % std::size_t(opt.shards)) != opt.shard) continue;
    ++out.total;
    if (done.count(plan.runs[i].id))
      ++out.skipped;
    else
      todo.push_back(&plan.runs[i]);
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
      std::vector<std::string> args = {exe,   "--log-level", "warn",
                                       "run", plan.base,     "--out",
                                       dir,   "--set",       "threads=" + std::to_string(threads_per_run)};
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
    std::string summary_text, error;
    {
      std::ifstream js(dir + "/summary.json");
      std::stringstream ss;
      if (js) ss << js.rdbuf();
      summary_text = ss.str();
    }
    const bool process_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!process_ok) {
      error = lastLine(dir + "/stdout.txt");
      if (WIFSIGNALED(status))
        error = "killed by signal " + std::to_string(WTERMSIG(status)) + (error.empty() ? "" : ": " + error);
    }
    if (g_stop && WIFSIGNALED(status)) continue;  // interrupted by us: not a result, rerun later
    const bool ok = db.record(plan, run, summary_text, process_ok, error, wall, &error) == "success";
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

}  // namespace vantage::experiments
