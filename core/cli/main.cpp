// The `vantage` command: run, validate, plugins, describe, sweep, report, view, lab, bench.
//
// Exit codes: 0 success; 2 a configuration, plugin or file error (one message, "vantage: error:
// ..."); 64 a usage error (unknown option, missing argument); 130 / 143 interrupted by SIGINT /
// SIGTERM (what was collected is written, summary status `interrupted`); 3 an internal error (a
// bug: please report it); `vantage lab check` exits 1 when a check fails.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "vantage/build_info.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/experiments/bench.hpp"
#include "vantage/experiments/labs.hpp"
#include "vantage/experiments/report.hpp"
#include "vantage/experiments/slurm.hpp"
#include "vantage/experiments/sweep_runner.hpp"
#include "vantage/experiments/viewer.hpp"
#include "vantage/mission.hpp"
#include "vantage/outputs.hpp"
#include "vantage/process_memory.hpp"
#include "vantage/registry.hpp"
#include "vantage/version.hpp"

using namespace vantage;
using namespace vantage::experiments;

namespace {

constexpr int kExitError = 2, kExitInternal = 3, kExitUsage = 64;

// SIGINT/SIGTERM: the first asks the mission to stop at its next safe point; a second one ends
// the process at once (the default action).
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onStopSignal(int sig) {
  g_signal = sig;
  g_stop.store(true);
  std::signal(sig, SIG_DFL);
}

// Until SIGINT or SIGTERM (the live page's server runs on its own threads meanwhile).
void waitForStop() {
  while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

std::vector<std::string> searchPath(const std::vector<std::string>& extra) {
  std::vector<std::string> dirs = extra;
  for (const auto& d : PluginRegistry::defaultSearchPath()) dirs.push_back(d);
  return dirs;
}

nlohmann::json schemaJson(const ParamSchema& schema) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& s : schema.specs()) {
    nlohmann::json p{{"name", s.name}, {"type", toString(s.type)}, {"unit", s.unit}, {"doc", s.doc}};
    p["default"] = s.type == ParamType::Plugin ? s.plugin_default
                   : s.default_value           ? formatValue(*s.default_value)
                                               : std::string("(unset)");
    if (s.plugin_role) p["role"] = toString(*s.plugin_role);
    if (s.min) p["min"] = *s.min;
    if (s.max) p["max"] = *s.max;
    if (!s.choices.empty()) p["choices"] = s.choices;
    params.push_back(p);
  }
  return params;
}

nlohmann::json constraintsJson(const ParamSchema& schema) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : schema.constraints()) out.push_back({{"constraint", c.description}, {"keys", c.keys}});
  return out;
}

void printSchemaTable(const ParamSchema& schema) {
  if (schema.specs().empty()) {
    std::cout << "  (no parameters)\n";
    return;
  }
  for (const auto& s : schema.specs()) {
    std::string def = s.type == ParamType::Plugin ? "{type: " + s.plugin_default + "}"
                      : s.default_value           ? formatValue(*s.default_value)
                                                  : "(unset)";
    std::cout << "  " << s.name << " (" << toString(s.type) << (s.unit.empty() ? "" : ", " + s.unit) << ") = " << def;
    const std::string c = s.constraint();
    if (!c.empty()) std::cout << "  [" << c << "]";
    std::cout << "\n      " << s.doc << "\n";
  }
  for (const auto& c : schema.constraints()) std::cout << "  constraint: " << c.description << "\n";
}

void setupLogging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("vantage");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
}

/// A non-negative integer that fits in 64 bits, or a ConfigError naming the option.
std::uint64_t parseCount(const std::string& text, const std::string& option) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    throw ConfigError(option + " " + text + ": expected a non-negative integer");
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno == ERANGE || *end) throw ConfigError(option + " " + text + ": too large (at most 18446744073709551615)");
  return v;
}

/// "i/N" with 0 <= i < N, nothing else.
void parseShard(const std::string& text, SweepOptions& o) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw ConfigError("--shard " + text + ": expected i/N with 0 <= i < N, e.g. 0/4");
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const std::uint64_t i = parseCount(a, "--shard"), n = parseCount(b, "--shard");
  if (n < 1 || i >= n || n > 100000) throw ConfigError("--shard " + text + ": expected i/N with 0 <= i < N, e.g. 0/4");
  o.shard = int(i);
  o.shards = int(n);
}

void printOutcome(const SweepPlan& plan, const SweepOptions& opt, const SweepOutcome& o) {
  std::printf("%s: %zu runs: %zu succeeded, %zu failed, %zu already recorded%s; database %s", plan.name.c_str(),
              o.total, o.succeeded, o.failed, o.skipped, o.interrupted ? " (interrupted: rerun to finish)" : "",
              o.database.c_str());
  if (o.reported) std::printf("; report %s/report/", opt.out_dir.c_str());
  if (!o.report_error.empty()) std::printf("; the report failed: %s", o.report_error.c_str());
  std::printf("\n");
}

std::vector<Override> overridesOf(const std::vector<std::string>& sets, const std::string& seed) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parseOverride(s));
  if (!seed.empty()) overrides.push_back({"seed", std::to_string(parseCount(seed, "--seed"))});
  return overrides;
}

int printMission(const MissionConfig& cfg, const MissionSummary& s, const std::string& out_dir) {
  std::printf("\n%s: %s (%s)\n", cfg.name.c_str(), toString(s.status), toString(s.termination));
  std::printf("  unknown target cells : %zu -> %zu of %zu", s.unknown_cells_initial, s.unknown_cells_final,
              s.target_cells);
  if (s.object_interior_cells && s.unknown_inside_object_final)
    std::printf(" (%zu of them among the %zu wholly inside the object)", *s.unknown_inside_object_final,
                *s.object_interior_cells);
  std::printf("\n");
  if (s.views_5mm) {
    std::printf("  main clouds at 5 mm  : F-score %.1f %% (precision %.1f %%, recall %.1f %%)\n",
                100.0 * s.views_5mm->fscore, 100.0 * s.views_5mm->precision, 100.0 * s.views_5mm->recall);
    std::printf("  lenient coverage     : %.1f %% (any cloud within a voxel)\n", 100.0 * *s.lenient_coverage);
  } else
    std::printf("  ground truth         : none (%s)\n", s.no_ground_truth.c_str());
  std::printf("  main / help clouds   : %zu / %zu\n", s.main_clouds, s.help_clouds);
  std::printf("  views evaluated      : %zu\n", s.views_evaluated);
  std::printf("  path / flight time   : %.2f m / %.1f s\n", s.path_length_m, s.flight_time_s);
  if (s.model_chamfer_m)
    std::printf("  model chamfer        : %.1f mm (accuracy %.1f mm, completeness %.1f mm)\n",
                1000 * *s.model_chamfer_m, 1000 * *s.model_accuracy_m, 1000 * *s.model_completeness_m);
  if (s.model_5mm) std::printf("  model F-score 5 mm   : %.1f %%\n", 100.0 * s.model_5mm->fscore);
  if (s.prior_error_m)
    std::printf("  pose error           : %.1f mm / %.2f deg estimated -> %.1f mm / %.2f deg registered\n",
                1000 * *s.prior_error_m, *s.prior_error_deg, 1000 * *s.refined_error_m, *s.refined_error_deg);
  if (s.prior_point_error_m)
    std::printf("  points' error        : %.1f mm estimated -> %.1f mm registered (mean, from their true place)\n",
                1000 * *s.prior_point_error_m, 1000 * *s.refined_point_error_m);
  std::printf("  wall time            : %.1f s\n  results in           : %s\n", s.wall_time_s, out_dir.c_str());
  if (s.status == MissionStatus::Interrupted) {
    std::printf("  interrupted          : %s\n", s.reason.c_str());
    return g_signal == SIGTERM ? 143 : 130;
  }
  return 0;
}

// The ROS side lives in a program of its own (plugins/executor/ros), so that this one links no
// ROS library; it is installed beside this one.
int execRosSim(const char* argv0, const std::vector<std::string>& args) {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) self = argv0;
  const std::string prog = (self.parent_path() / "vantage-ros-sim").string();
  if (!std::filesystem::exists(prog)) {
    std::fprintf(stderr,
                 "vantage: error: %s: not built; this Vantage was built without ROS 1 (install the ROS packages "
                 "of scripts/debian-packages.txt, then scripts/setup)\n",
                 prog.c_str());
    return kExitError;
  }
  std::vector<char*> av{const_cast<char*>(prog.c_str())};
  for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
  av.push_back(nullptr);
  ::execv(prog.c_str(), av.data());
  std::fprintf(stderr, "vantage: error: cannot run %s: %s\n", prog.c_str(), std::strerror(errno));
  return kExitError;
}

}  // namespace

int main(int argc, char** argv) {
  // Every vantage command is a process that ends: what a mission frees step after step is
  // allocated again the next, so keep it rather than have the kernel zero it anew.
  vantage::keepFreedMemory(std::getenv("GLIBC_TUNABLES"));
  CLI::App app{"Vantage " VANTAGE_VERSION_STRING
               ": next-best-view planning for object modelling with UAVs.\n"
               "Examples:\n"
               "  vantage run configs/thesis.yaml --out results/demo\n"
               "  vantage run configs/thesis.yaml --set scorer.sigma=0.2 --seed 3\n"
               "  vantage validate configs/cage_router.yaml\n"
               "  vantage plugins\n"
               "  vantage describe hill_climb\n"
               "  vantage lab check 1 --dir build\n"
               "Exit codes: 0 success, 2 configuration/plugin/file error, 64 usage error, 130/143 interrupted,\n"
               "3 internal error (docs/errors.md lists every error); vantage lab check: 1 when a check fails.",
               "vantage"};
  app.require_subcommand(1);
  std::string log_level = "info";
  std::vector<std::string> plugin_dirs;
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--plugin-path", plugin_dirs, "extra plugin folder (searched first; also VANTAGE_PLUGIN_PATH)");
  app.set_version_flag("--version", std::string(VANTAGE_VERSION_STRING " (") + vantage::gitDescribe() + ")");

  std::string config_path, out_dir, seed;
  std::vector<std::string> sets;
  bool overwrite = false;
  auto* run = app.add_subcommand("run", "run one mission and write its results");
  run->add_option("config", config_path, "mission config (YAML)")->required();
  run->add_option("--out", out_dir, "run directory; must be empty or new (default: results/<mission name>)");
  run->add_flag("--overwrite", overwrite, "clear the run directory first when it holds a previous run");
  run->add_option("--set", sets, "override a config value, e.g. --set scorer.sigma=0.2 (repeatable)");
  run->add_option("--seed", seed, "override the config's seed");
  std::vector<std::string> variant_dirs, variant_sets;
  std::vector<std::vector<std::string>> variants;  // per --variant, its --variant-set overrides
  auto* variant_opt = run->add_option("--variant", variant_dirs,
                                      "one more run into DIR on the same flight, modelled with the --variant-set "
                                      "overrides that follow it (repeatable; with no --out, only the variants)");
  auto* variant_set_opt = run->add_option("--variant-set", variant_sets,
                                          "a modeler override of the --variant before it, e.g. --variant-set "
                                          "modeler.environment_anchor=false (repeatable)");
  ServeOptions serve_opt;
  bool run_view = false;
  auto* run_view_flag = run->add_flag(
      "--view", run_view, "serve the run's page while it flies (http://127.0.0.1:8765/ by default), then until Ctrl-C");
  auto serveOptions = [&](CLI::App* cmd, CLI::Option* needs) {
    cmd->add_option("--port", serve_opt.port, "the page's port (0: any free one)")
        ->capture_default_str()
        ->check(CLI::Range(0, 65535))
        ->needs(needs);
    cmd->add_option("--bind", serve_opt.bind, "the address to listen on (0.0.0.0: every interface)")
        ->capture_default_str()
        ->needs(needs);
  };
  serveOptions(run, run_view_flag);

  auto* validate = app.add_subcommand(
      "validate", "check a config without running it (loads its scene and meshes, configures every plugin)");
  validate->add_option("config", config_path, "mission config (YAML)")->required();
  validate->add_option("--set", sets, "override a config value (repeatable)");
  validate->add_option("--seed", seed, "override the config's seed");
  bool print_resolved = false;
  validate->add_flag("--print", print_resolved, "print the resolved config");

  bool json = false;
  auto* plugins = app.add_subcommand("plugins", "list every plugin by role");
  plugins->add_flag("--json", json, "machine-readable output with every parameter schema");

  std::string name;
  auto* describe = app.add_subcommand("describe", "show a plugin's parameters (or a core section's)");
  describe
      ->add_option("name", name,
                   "plugin name (ROLE/NAME where two roles share it, e.g. scorer/python), a core section "
                   "(scene, camera, map, ...), or the output fields (summary, iterations)")
      ->required();
  bool markdown = false;
  describe->add_flag("--markdown", markdown, "print the parameter table in Markdown (as in the READMEs)");

  std::vector<std::string> sweep_files;
  std::string shard_text;
  SweepOptions sweep_opt;
  bool slurm = false, slurm_dry = false, slurm_wait = false, list_runs = false;
  int slurm_shards = 0;
  auto* sweep = app.add_subcommand("sweep", "run many missions from a sweep file, in parallel and resumable");
  sweep
      ->add_option("files", sweep_files,
                   "sweep file (YAML, see docs/ablation.md); several share one pool of --jobs missions")
      ->required();
  sweep
      ->add_option("--out", sweep_opt.out_dir,
                   "sweep directory (results.sqlite, runs/<id>/); with several files, each sweep goes to "
                   "DIR/<its name>")
      ->required();
  sweep->add_option("--jobs", sweep_opt.jobs, "missions at a time (0 = the cores)")->check(CLI::Range(0, 1024));
  sweep->add_option("--shard", shard_text, "run only shard i of N (i/N), into shards/shard-i-of-N.sqlite");
  sweep->add_flag("--retry-failed", sweep_opt.retry_failed, "run again the runs recorded as failed");
  sweep->add_flag("--rerun-changed", sweep_opt.rerun_changed,
                  "run again the runs recorded with another config or Vantage version (else: refused)");
  sweep->add_flag("--quiet", sweep_opt.quiet, "no progress line");
  sweep->add_flag("--report", sweep_opt.report,
                  "write each sweep's report (DIR/report/, as `vantage report DIR`) once its last run is recorded");
  sweep->add_flag("--validate", list_runs, "expand and validate every run, then list them and stop");
  sweep->add_flag("--slurm", slurm, "write a SLURM job array (one task per shard) and submit it with sbatch");
  sweep->add_flag("--slurm-dry-run", slurm_dry, "write the SLURM batch script without submitting it");
  sweep->add_flag("--slurm-wait", slurm_wait, "with --slurm: wait for the job array to finish (sbatch --wait)");
  sweep->add_option("--slurm-shards", slurm_shards, "array tasks (default: min(flights, 64); docs/ablation.md)")
      ->check(CLI::Range(1, 100000));

  std::string report_dir;
  bool no_plots = false;
  auto* report = app.add_subcommand("report", "tables and plots of a sweep directory (merges shard databases)");
  report->add_option("dir", report_dir, "sweep directory")->required();
  report->add_flag("--no-plots", no_plots, "tables only");
  bool report_html = false;
  report->add_flag("--html", report_html,
                   "also DIR/report/report.html: tables and interactive curves, each run's view.html linked "
                   "(written where missing)");

  std::string view_dir;
  ViewOptions view_opt;
  auto* view = app.add_subcommand("view", "write RUN_DIR/view.html: the run in 3-D in any browser (docs/viewer.md)");
  view->add_option("run_dir", view_dir, "a run folder (vantage run --out)")->required();
  view->add_option("--out", view_opt.out_file, "the page's path (default RUN_DIR/view.html)");
  bool view_serve = false;
  serveOptions(view,
               view->add_flag("--serve", view_serve, "serve the page over HTTP instead of writing it (until Ctrl-C)"));

  auto* ros_sim = app.add_subcommand(
      "ros-sim", "a simulated MAVROS UAV and depth camera on ROS topics, for the ros executor (docs/real-uav.md)");
  ros_sim->prefix_command();
  ros_sim->set_help_flag();  // vantage-ros-sim answers --help itself

  auto* lab = app.add_subcommand("lab", "the teaching labs (docs/labs/): list them, or grade one");
  lab->require_subcommand(1);
  auto* lab_list = lab->add_subcommand("list", "the labs that have a checker");
  auto* lab_check = lab->add_subcommand(
      "check", "grade a lab: your plugins on hand-made maps, against the shipped ones, in short missions");
  int lab_number = 0;
  std::string lab_dir, lab_work;
  lab_check->add_option("lab", lab_number, "lab number")->required();
  lab_check->add_option("--dir", lab_dir,
                        "the lab's build folder (holding plugins/), or the plugin folder; for lab 2 the lab folder "
                        "(default: build, and . for lab 2)");
  lab_check->add_option("--work", lab_work, "where the checks' missions are written (default DIR/check)");

  auto* bench = app.add_subcommand("bench", "benchmarks (see docs/performance.md)");
  bench->require_subcommand(1);
  auto* bench_eval = bench->add_subcommand("eval", "view evaluation: reference vs fast engine, full 65,856-view sweep");
  BenchEvalOptions bench_opt;
  bool bench_json = false;
  bench_eval->add_flag("--json", bench_json, "machine-readable output");
  bench_eval->add_option("--threads", bench_opt.threads, "worker threads for both engines (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  bench_eval->add_option("--reference-views", bench_opt.reference_subset, "views of the sweep the reference scores")
      ->check(CLI::Range(1, 1000000));
  bench_eval->add_option("--vdb-views", bench_opt.vdb_subset, "views of the sweep OpenVDB's DDA scores")
      ->check(CLI::Range(1, 1000000));
  auto* bench_scale = bench->add_subcommand(
      "scale", "cost per view and per map update against resolution, target size and rays, beside OctoMap's");
  BenchScaleOptions bench_scale_opt;
  bench_scale->add_flag("--json", bench_json, "machine-readable output");
  bench_scale->add_option("--resolutions", bench_scale_opt.resolutions_m, "map resolutions (m) to vary")
      ->check(CLI::Range(0.001, 1.0));
  bench_scale->add_option("--targets", bench_scale_opt.targets_m, "target widths (m) to vary")
      ->check(CLI::Range(0.05, 100.0));
  bench_scale->add_option("--ray-steps", bench_scale_opt.ray_steps, "pixel steps to vary (640 x 480 / step rays)")
      ->check(CLI::Range(1, 64));
  bench_scale->add_option("--reference-views", bench_scale_opt.reference_views, "views OctoMap's way scores a point")
      ->check(CLI::Range(1, 24));
  bench_scale->add_option("--threads", bench_scale_opt.threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  auto* bench_mission =
      bench->add_subcommand("mission", "one mission repeated in this process: median wall time per stage");
  BenchMissionOptions bench_mission_opt;
  bench_mission->add_option("config", bench_mission_opt.config, "mission config")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  bench_mission->add_option("--repeats", bench_mission_opt.repeats, "runs; the report gives medians")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_mission->add_flag("--json", bench_json, "machine-readable output");

  try {
    app.parse(argc, argv);
    // Each --variant-set belongs to the --variant before it (CLI11 keeps the order it parsed).
    std::size_t next_set = 0;
    for (const CLI::Option* o : run->parse_order()) {
      if (o == variant_opt) variants.emplace_back();
      if (o != variant_set_opt) continue;
      const std::string& text = variant_sets.at(next_set++);
      if (variants.empty()) throw CLI::ValidationError("--variant-set", "'" + text + "' comes before any --variant");
      const std::string key = text.substr(0, text.find('='));
      if (key != "modeler" && key.rfind("modeler.", 0) != 0)
        throw CLI::ValidationError("--variant-set", "'" + text +
                                                        "': a variant shares the flight, so it may change only the "
                                                        "modeller (modeler or modeler.<key>)");
      variants.back().push_back(text);
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "vantage: error: %s (see vantage --help%s)\n", e.what(),
                 app.get_subcommands().empty()
                     ? ""
                     : (", or vantage " + app.get_subcommands()[0]->get_name() + " --help").c_str());
    return kExitUsage;
  }
  setupLogging(log_level);
  if (*ros_sim) return execRosSim(argv[0], ros_sim->remaining());

  try {
    for (const auto& d : plugin_dirs) {
      std::error_code ec;
      if (!std::filesystem::is_directory(d, ec))
        throw ConfigError("--plugin-path " + d + ": no such folder (it should hold vantage_<role>_<name>.so files)");
    }
    if (*lab_list) {
      for (const auto& l : labs())
        std::printf("  %d  %-38s docs/labs/%s (%s)\n", l.number, l.title.c_str(), l.folder.c_str(), l.plugins.c_str());
      return 0;
    }
    if (*lab_check) {
      const LabResult r = checkLab(lab_number, lab_dir, lab_work);
      std::cout << toText(r);
      return r.ok() ? 0 : 1;
    }
    if (*bench_scale) {
      const BenchScaleResult r = benchScale(bench_scale_opt);
      std::cout << (bench_json ? toJson(r) + "\n" : toText(r));
      return 0;
    }
    if (*bench_eval) {
      const BenchEvalResult r = benchEval(bench_opt);
      std::cout << (bench_json ? toJson(r) + "\n" : toText(r));
      return 0;
    }
    PluginRegistry registry(searchPath(plugin_dirs));
    if (*report) {
      ReportOptions ro;
      ro.plots = !no_plots;
      ro.html = report_html;
      ro.registry = &registry;
      std::cout << writeReport(report_dir, ro) << "\nwritten to " << report_dir << "/report/"
                << (report_html ? " (open report/report.html in a browser)" : "") << "\n";
      return 0;
    }
    if (*view) {
      if (!view_serve) {
        std::cout << "written " << writeView(view_dir, registry, view_opt) << " (open it in a browser)\n";
        return 0;
      }
      PageServer server(serve_opt);
      server.publish(viewData(view_dir, registry, view_opt), true);
      std::signal(SIGINT, onStopSignal);
      std::signal(SIGTERM, onStopSignal);
      std::cout << "serving " << view_dir << " at " << server.url() << " (Ctrl-C ends)" << std::endl;
      waitForStop();
      return 0;
    }
    if (*bench_mission) {
      const BenchMissionResult r = benchMission(bench_mission_opt, registry);
      std::cout << (bench_json ? toJson(r) + "\n" : toText(r));
      return 0;
    }
    // A broken library costs only its own plugins: name it, keep the others working. Only what
    // is known without loading every library (a library is loaded when first used).
    for (const auto& p : registry.problemsSoFar()) spdlog::warn("skipped plugin library '{}': {}", p.library, p.error);
    if (*sweep && sweep_files.size() > 1) {
      if (!shard_text.empty() || slurm || slurm_dry)
        throw ConfigError("--shard and --slurm take one sweep file (got " + std::to_string(sweep_files.size()) +
                          "); run each sweep on its own");
      std::vector<SweepPlan> plans;
      std::vector<SweepOptions> options;
      for (const std::string& file : sweep_files) {
        plans.push_back(loadSweep(file, registry));
        options.push_back(sweep_opt);
        options.back().out_dir = sweep_opt.out_dir + "/" + plans.back().name;
      }
      if (list_runs) {
        for (const SweepPlan& plan : plans) {
          for (const auto& r : plan.runs) std::cout << plan.name << "/" << r.id << "\n";
          std::cout << plan.name << ": " << plan.runs.size() << " runs, all valid, into " << sweep_opt.out_dir << "/"
                    << plan.name << "\n";
        }
        return 0;
      }
      const std::vector<SweepOutcome> outcomes = runSweeps(plans, options);
      bool report_failed = false;
      for (std::size_t i = 0; i < plans.size(); ++i) {
        printOutcome(plans[i], options[i], outcomes[i]);
        report_failed = report_failed || !outcomes[i].report_error.empty();
      }
      return outcomes.front().interrupted ? 130 : report_failed ? 2 : 0;
    }
    if (*sweep) {
      if (!shard_text.empty()) parseShard(shard_text, sweep_opt);
      if (sweep_opt.report && (sweep_opt.shards > 1 || slurm || slurm_dry))
        throw ConfigError(
            "--report with --shard or --slurm: a shard's report would hold only its own runs; run "
            "`vantage report " +
            sweep_opt.out_dir + "` once every shard has finished");
      const SweepPlan plan = loadSweep(sweep_files.front(), registry);
      std::vector<const SweepRun*> runs;
      for (const auto& r : plan.runs) runs.push_back(&r);
      const std::size_t flights = flightsOf(runs).size();
      if (list_runs) {
        for (const auto& r : plan.runs) std::cout << r.id << "\n";
        std::cout << plan.runs.size() << " runs, all valid";
        if (flights < runs.size())
          std::cout << "; " << flights << " flights (runs that differ only in their modeller share one)";
        std::cout << "\n";
        return 0;
      }
      if (slurm || slurm_dry) {
        const int shards = slurm_shards > 0 ? slurm_shards : int(std::min<std::size_t>(flights, 64));
        const std::string script = writeSlurmScript(plan, sweep_opt.out_dir, shards, std::max(1, sweep_opt.jobs));
        std::cout << "SLURM batch script: " << script << " (" << plan.runs.size() << " runs, " << shards << " tasks)\n";
        if (slurm_dry) return 0;
        const std::string cmd = std::string("sbatch ") + (slurm_wait ? "--wait " : "") + "\"" + script + "\"";
        const int rc = std::system(cmd.c_str());
        if (rc != 0) throw Error("sbatch failed (exit " + std::to_string(rc) + "): is SLURM running here?");
        std::cout << "then: vantage report " << sweep_opt.out_dir << "\n";
        return 0;
      }
      const SweepOutcome o = runSweep(plan, sweep_opt);
      printOutcome(plan, sweep_opt, o);
      return o.interrupted ? 130 : o.report_error.empty() ? 0 : 2;
    }
    if (*plugins) {
      if (json) {
        nlohmann::json j = nlohmann::json::object();
        for (int r = 0; r < kRoleCount; ++r) {
          nlohmann::json arr = nlohmann::json::array();
          for (const auto* p : registry.plugins(static_cast<Role>(r)))
            arr.push_back({{"name", p->name},
                           {"summary", p->summary},
                           {"library", p->library},
                           {"parameters", schemaJson(p->schema)},
                           {"constraints", constraintsJson(p->schema)}});
          j[toString(static_cast<Role>(r))] = arr;
        }
        nlohmann::json broken = nlohmann::json::array();
        for (const auto& p : registry.problems()) broken.push_back({{"library", p.library}, {"error", p.error}});
        j["skipped_libraries"] = broken;
        std::cout << j.dump(2) << "\n";
      } else {
        for (int r = 0; r < kRoleCount; ++r) {
          const Role role = static_cast<Role>(r);
          std::cout << toString(role) << " (default: " << defaultPluginType(role) << ")\n";
          for (const auto* p : registry.plugins(role)) std::printf("  %-22s %s\n", p->name.c_str(), p->summary.c_str());
        }
        if (!registry.problems().empty()) {
          std::cout << "skipped libraries (their plugins are not available):\n";
          for (const auto& p : registry.problems()) std::cout << "  " << p.library << ": " << p.error << "\n";
        }
      }
      return 0;
    }
    if (*describe) {
      if (name == "summary" || name == "iterations") {
        if (!markdown)
          std::cout << "output fields of " << (name == "summary" ? "summary.json" : "iterations.csv") << "\n";
        std::cout << outputFieldsMarkdown(name);
        return 0;
      }
      const auto& sections = CoreSections::names();
      if (std::find(sections.begin(), sections.end(), name) != sections.end()) {
        if (markdown) {
          std::cout << markdownTable(CoreSections::schema(name));
          return 0;
        }
        std::cout << "core section '" << name << "'\n";
        printSchemaTable(CoreSections::schema(name));
        return 0;
      }
      // ROLE/NAME picks one role's plugin where two roles share a name (scorer/python).
      std::vector<const PluginInfo*> found;
      if (const auto slash = name.find('/'); slash != std::string::npos) {
        Role role;
        if (!parseRole(name.substr(0, slash), role))
          throw PluginError("describe " + name + ": '" + name.substr(0, slash) +
                            "' is not a role (initializer, scorer, optimizer, path_planner, collision_checker, "
                            "executor, modeler)");
        if (const PluginInfo* p = registry.tryFind(role, name.substr(slash + 1))) found.push_back(p);
      } else {
        found = registry.findAnyRole(name);
      }
      if (markdown && found.size() > 1) {
        std::string roles;
        for (const auto* p : found)
          roles += (roles.empty() ? "" : " or ") + std::string(toString(p->role)) + "/" + name;
        throw PluginError("describe " + name + " --markdown: plugins of several roles are named '" + name +
                          "'; say which: " + roles);
      }
      if (found.empty()) {
        std::string all;
        for (const auto& p : registry.plugins()) all += (all.empty() ? "" : ", ") + p.name;
        throw PluginError("no plugin named '" + name + "'; available: " + all);
      }
      for (const auto* p : found) {
        if (markdown) {
          std::cout << markdownTable(p->schema);
          continue;
        }
        std::cout << toString(p->role) << " '" << p->name << "': " << p->summary << "\n  library: " << p->library
                  << "\nparameters:\n";
        printSchemaTable(p->schema);
      }
      return 0;
    }
    const MissionConfig cfg = loadConfig(config_path, registry, overridesOf(sets, seed));
    if (*validate) {
      MissionCheck().check(cfg, registry);
      if (print_resolved) {
        YAML::Emitter e;
        e << cfg.resolved();
        std::cout << e.c_str() << "\n";
      }
      std::cout << config_path << ": valid (" << cfg.name << ", seed " << cfg.seed << ")\n";
      return 0;
    }
    if (out_dir.empty() && variants.empty()) out_dir = "results/" + cfg.name;
    std::vector<MissionConfig> configs;
    std::vector<std::string> dirs;
    if (!out_dir.empty()) configs.push_back(cfg), dirs.push_back(out_dir);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      std::vector<Override> overrides = overridesOf(sets, seed);
      for (const auto& v : variants[k]) overrides.push_back(parseOverride(v));
      configs.push_back(loadConfig(config_path, registry, overrides));
      dirs.push_back(variant_dirs[k]);
    }
    RunOptions opt;
    opt.overwrite = overwrite;
    opt.stop = &g_stop;
    std::unique_ptr<PageServer> server;
    std::unique_ptr<LiveRunData> live;
    if (run_view) {
      server = std::make_unique<PageServer>(serve_opt);
      live = std::make_unique<LiveRunData>(configs.front());
      opt.on_progress = [&](const MissionProgress& p) { server->publish(live->update(p), p.done); };
      std::cout << "live view at " << server->url() << " (open it in a browser)" << std::endl;
    }
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    const std::vector<MissionSummary> runs = runMissions(configs, dirs, registry, opt);
    int rc = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) rc = std::max(rc, printMission(configs[k], runs[k], dirs[k]));
    if (server && rc == 0) {
      std::cout << "  page                 : " << writeView(dirs.front(), registry) << "\nthe live page stays at "
                << server->url() << " until Ctrl-C" << std::endl;
      waitForStop();
    }
    return rc;
  } catch (const Error& e) {
    std::fprintf(stderr, "vantage: error: %s\n", e.what());
    return kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vantage: internal error: %s (a bug: please report it with the command line)\n", e.what());
    return kExitInternal;
  }
}
