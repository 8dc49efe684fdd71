// `vantage sweep` and `vantage report`: expansion, validation, parallel runs into SQLite,
// resuming after kill -9, sharding and merging, statistics.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/experiments/sweep_plan.hpp"
#include "vantage/experiments/sweep_runner.hpp"

using namespace vantage;
using namespace vantage::experiments;
namespace fs = std::filesystem;

namespace {
std::string data(const std::string& f) { return std::string(VANTAGE_SOURCE_DIR) + "/tests/integration/data/" + f; }

// Runs the CLI; a command that hangs (a SLURM job that never starts) is killed after 5 minutes.
int cli(const std::string& args, std::string* out = nullptr) {
  const std::string cmd = "timeout 300 " + std::string(VANTAGE_CLI) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
  const int status = ::pclose(p);
  if (out) *out = text;
  return WEXITSTATUS(status);
}

// Rows of a query, each a vector of column texts.
std::vector<std::vector<std::string>> query(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::vector<std::string>> rows;
  while (sqlite3_step(st) == SQLITE_ROW) {
    std::vector<std::string> r;
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const auto* t = sqlite3_column_text(st, c);
      r.push_back(t ? reinterpret_cast<const char*>(t) : "");
    }
    rows.push_back(r);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}
}  // namespace

TEST(Sweep, GridZipVariantsAndExcludesExpand) {
  const SweepPlan grid = loadSweep(data("grid_sweep.yaml"), test::registry());
  // 2 variants x (3 x 2 - 1 excluded) combinations x 3 seeds.
  EXPECT_EQ(grid.runs.size(), 2u * 5u * 3u);
  EXPECT_EQ(grid.axes, (std::vector<std::string>{"variant", "initializer.n", "scorer.sigma"}));
  std::set<std::string> ids;
  for (const auto& r : grid.runs) {
    ids.insert(r.id);
    EXPECT_FALSE(r.values[1].second == "6" && r.values[2].second == "0.2") << r.id;
    EXPECT_GE(r.seed, 10u);
    EXPECT_LE(r.seed, 12u);
  }
  EXPECT_EQ(ids.size(), grid.runs.size());
  EXPECT_EQ(loadSweep(data("grid_sweep.yaml"), test::registry()).runs[7].id, grid.runs[7].id)
      << "ids are deterministic";
  const SweepPlan zip = loadSweep(data("zip_sweep.yaml"), test::registry());
  ASSERT_EQ(zip.runs.size(), 2u);
  EXPECT_EQ(zip.runs[1].values[0].second, "12");
  EXPECT_EQ(zip.runs[1].values[1].second, "4");
}

TEST(Sweep, EveryRunIsValidatedFirstAndErrorsNameTheRunAndKey) {
  try {
    loadSweep(data("bad_sweep.yaml"), test::registry());
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_sweep.yaml: run 'scorer.sigma_-2__seed_1"), std::string::npos) << m;
    EXPECT_NE(m.find("--set scorer.sigma: scorer.sigma = -2. Violated constraint"), std::string::npos) << m;
  }
  for (const char* shipped :
       {"configs/sweeps/scorers.yaml", "configs/sweeps/n_views.yaml", "configs/sweeps/cage_objects.yaml",
        "configs/experiments/n_views.yaml", "configs/experiments/cage.yaml", "configs/experiments/ablation.yaml"})
    EXPECT_GT(loadSweep(test::sourcePath(shipped), test::registry()).runs.size(), 10u) << shipped;
  for (const char* shipped :
       {"configs/experiments/validation_exhaustive.yaml", "configs/experiments/validation_hill_climb.yaml"})
    EXPECT_EQ(loadSweep(test::sourcePath(shipped), test::registry()).runs.size(), 5u) << shipped;
}

// A cross-field constraint a plugin declares refuses the whole sweep before anything runs.
TEST(Sweep, AConstraintViolationRefusesTheSweepBeforeAnyRun) {
  const std::string dir = test::tempDir("sweep_constraint");
  std::string out;
  EXPECT_EQ(cli("sweep " + data("constraint_sweep.yaml") + " --out " + dir + " --quiet", &out), 2) << out;
  EXPECT_NE(out.find("run 'inverted__seed_1"), std::string::npos) << out;
  EXPECT_NE(out.find("initializer.min_elevation_deg = 50, initializer.max_elevation_deg = 40. Violated constraint: "
                     "min_elevation_deg < max_elevation_deg"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir + "/results.sqlite")) << "nothing ran";
  EXPECT_FALSE(fs::exists(dir + "/runs"));
}

// Rows of a query, or nothing while the database cannot answer it yet (not created, not yet
// switched to WAL or without its tables, locked by the writer): for polling.
std::optional<std::vector<std::vector<std::string>>> tryQuery(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return std::nullopt;
  }
  sqlite3_busy_timeout(db, 2000);
  sqlite3_stmt* st = nullptr;
  std::optional<std::vector<std::vector<std::string>>> rows;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
    rows.emplace();
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      std::vector<std::string> r;
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        const auto* t = sqlite3_column_text(st, c);
        r.push_back(t ? reinterpret_cast<const char*>(t) : "");
      }
      rows->push_back(r);
    }
    if (rc != SQLITE_DONE) rows.reset();
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}

// Waits (up to `timeout`) until `ready` holds; false on timeout.
template <class F>
bool waitFor(F ready, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ready();
}

// Processes whose command line mentions `text` (other than this test).
std::vector<pid_t> processesMentioning(const std::string& text) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = test::readFile((e.path() / "cmdline").string());
    const pid_t pid = std::stoi(name);
    if (pid != ::getpid() && cmd.find(text) != std::string::npos) out.push_back(pid);
  }
  return out;
}

pid_t startSweep(const std::string& file, const std::string& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(VANTAGE_CLI, VANTAGE_CLI, "sweep", file.c_str(), "--out", dir.c_str(), "--jobs", "1", "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Kill -9 in the middle, rerun the same command at once: the child mission died with the sweep
// (no orphan flying a run twice), every run recorded exactly once, the database sound.
TEST(Sweep, ResumesAfterKillNineWithoutCountingARunTwice) {
  const std::string dir = test::tempDir("sweep_kill");
  const pid_t pid = startSweep(data("tiny_sweep.yaml"), dir);
  const std::string db = dir + "/results.sqlite";
  auto recorded = [&] {
    const auto rows = tryQuery(db, "SELECT run_id FROM runs");
    return rows ? rows->size() : 0u;
  };
  ASSERT_TRUE(waitFor([&] { return recorded() >= 1; }, std::chrono::seconds(120))) << "no run was recorded";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  // The mission in flight dies with its sweep.
  EXPECT_TRUE(waitFor([&] { return processesMentioning(dir).empty(); }, std::chrono::seconds(10)))
      << "an orphan child of the killed sweep still runs";
  const std::size_t before = recorded();
  EXPECT_GE(before, 1u);
  EXPECT_LT(before, 4u) << "the kill came too late to test anything";
  std::string out;
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + dir + " --jobs 2 --quiet", &out), 0) << out;
  EXPECT_NE(out.find(std::to_string(before) + " already recorded"), std::string::npos) << out;
  const auto rows = query(db, "SELECT run_id, status FROM runs ORDER BY run_id");
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& r : rows) EXPECT_EQ(r[1], "success") << r[0];
  EXPECT_EQ(query(db, "SELECT run_id, COUNT(*) AS n_steps FROM iterations GROUP BY run_id HAVING n_steps != 1").size(),
            0u);
  EXPECT_EQ(query(db, "PRAGMA integrity_check")[0][0], "ok");
  EXPECT_EQ(query(db, "SELECT COUNT(DISTINCT ax_scorer_type) FROM runs")[0][0], "2");
  // Each run folder holds one run: its log names one mission start.
  for (const auto& r : rows) {
    std::ifstream log(dir + "/runs/" + r[0] + "/log.txt");
    std::string line;
    int starts = 0;
    while (std::getline(log, line)) starts += line.find("initial views, target box") != std::string::npos;
    EXPECT_EQ(starts, 1) << r[0];
  }
}

// Two sweeps on one folder: the second is refused while the first runs.
TEST(Sweep, ASecondSweepOnTheSameFolderIsRefused) {
  const std::string dir = test::tempDir("sweep_twice");
  const pid_t first = startSweep(data("tiny_sweep.yaml"), dir);
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir + "/results.sqlite.lock") && fs::exists(dir + "/runs"); },
                      std::chrono::seconds(60)));
  std::string out;
  const int rc = cli("sweep " + data("tiny_sweep.yaml") + " --out " + dir + " --quiet", &out);
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("another vantage sweep (pid " + std::to_string(first) + ") is running"), std::string::npos) << out;
}

// A changed sweep resumed on the same folder is refused, naming the runs; --rerun-changed runs
// them again, so no row keeps a result of the old config.
TEST(Sweep, AChangedSweepIsRefusedOrRerunNeverMixed) {
  const std::string dir = test::tempDir("sweep_changed");
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + dir + " --jobs 2 --quiet"), 0);
  const std::string hash_before = query(dir + "/results.sqlite", "SELECT config_hash FROM runs LIMIT 1")[0][0];
  // The same sweep with another view budget.
  std::string text = test::readFile(data("tiny_sweep.yaml"));
  text.replace(text.find("termination.max_views: 1"), 24, "termination.max_views: 2");
  const std::string changed = test::tempDir("sweep_changed_file") + "/tiny.yaml";
  text.replace(text.find("base: ../../../configs/thesis.yaml"), 34, "base: " + test::sourcePath("configs/thesis.yaml"));
  std::ofstream(changed) << text;
  std::string out;
  EXPECT_EQ(cli("sweep " + changed + " --out " + dir + " --quiet", &out), 2) << out;
  EXPECT_NE(out.find("4 run(s) in '" + dir + "/results.sqlite' were recorded with another config"), std::string::npos)
      << out;
  ASSERT_EQ(cli("sweep " + changed + " --out " + dir + " --jobs 2 --quiet --rerun-changed", &out), 0) << out;
  for (const auto& r : query(dir + "/results.sqlite", "SELECT run_id, config_hash, main_clouds FROM runs")) {
    EXPECT_NE(r[1], hash_before) << r[0];
    EXPECT_EQ(r[2], "2") << r[0] << ": the run was flown again with max_views 2";
  }
}

// Two shards into two databases, merged by the report, equal a local run of the same sweep.
TEST(Sweep, ShardsMergeToTheLocalResultAndTheReportComputesTheStatistics) {
  const std::string local = test::tempDir("sweep_local"), sharded = test::tempDir("sweep_sharded");
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + local + " --jobs 2 --quiet"), 0);
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + sharded + " --shard 0/2 --quiet"), 0);
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + sharded + " --shard 1/2 --quiet"), 0);
  EXPECT_EQ(query(sharded + "/shards/shard-0-of-2.sqlite", "SELECT run_id FROM runs").size(), 2u);
  const std::string sql =
      "SELECT run_id, unknown_cells_final, views_fscore_5mm, model_chamfer_m FROM runs ORDER BY run_id";
  auto merged = query(sharded + "/shards/shard-0-of-2.sqlite", sql);
  for (auto& r : query(sharded + "/shards/shard-1-of-2.sqlite", sql)) merged.push_back(r);
  std::sort(merged.begin(), merged.end());
  EXPECT_EQ(merged, query(local + "/results.sqlite", sql)) << "same config and seed, same numbers";

  std::string out;
  ASSERT_EQ(cli("report " + sharded + " --no-plots", &out), 0) << out;
  ASSERT_EQ(cli("report " + local, &out), 0) << out;
  for (const char* f : {"summary.md", "summary.csv", "curves.csv", "recall_5mm_vs_views.png", "unknown_vs_path.png"})
    EXPECT_TRUE(fs::exists(local + "/report/" + f)) << f;
  // The report's mean and standard deviation of unknown_final per scorer, checked by hand.
  std::map<std::string, std::vector<double>> by;
  for (const auto& r : query(local + "/results.sqlite", "SELECT ax_scorer_type, unknown_cells_final FROM runs"))
    by[r[0]].push_back(std::stod(r[1]));
  std::ifstream csv(local + "/report/summary.csv");
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    return f;
  };
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name << " in " << line;
    return std::size_t(it - header.begin());
  };
  const std::size_t mean_col = column("unknown_cells_final_mean"), sd_col = column("unknown_cells_final_sd"),
                    ci_col = column("unknown_cells_final_ci95"), type_col = column("scorer.type");
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = split(line);
    const std::string scorer = f[type_col].substr(1, f[type_col].size() - 2);
    const auto& v = by.at(scorer);
    ASSERT_EQ(v.size(), 2u);
    const double mean = (v[0] + v[1]) / 2, sd = std::abs(v[0] - v[1]) / std::sqrt(2.0);
    EXPECT_NEAR(std::stod(f[mean_col]), mean, 1e-9) << scorer;
    EXPECT_NEAR(std::stod(f[sd_col]), sd, 1e-9) << scorer;
    EXPECT_NEAR(std::stod(f[ci_col]), 12.706 * sd / std::sqrt(2.0), 1e-6) << "t(0.975, 1) = 12.706";
    ++rows;
  }
  EXPECT_EQ(rows, 2);
}

TEST(Sweep, SlurmDryRunWritesAJobArray) {
  const std::string dir = test::tempDir("sweep_slurm");
  std::string out;
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + dir + " --slurm-dry-run --slurm-shards 2", &out), 0)
      << out;
  std::ifstream in(dir + "/slurm/sweep.sbatch");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("#SBATCH --array=0-1"), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("--shard \"${SLURM_ARRAY_TASK_ID}/2\""), std::string::npos) << s.str();
  EXPECT_FALSE(fs::exists(dir + "/results.sqlite")) << "a dry run runs nothing";
}

// The real thing: a one-node SLURM cluster (scripts/slurm-local start, which .ci/run calls) runs
// the sweep as a job array of two shards; the merged databases equal a local run.
TEST(Sweep, SlurmClusterRunsTheJobArray) {
  std::string info;
  if (cli("--version") != 0 || ::system("sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mix|alloc'") != 0)
    GTEST_SKIP() << "no SLURM cluster answers here: start one with `scripts/slurm-local start` (as root; .ci/run does)";
  const std::string local = test::tempDir("slurm_local"), cluster = test::tempDir("slurm_cluster");
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + local + " --jobs 2 --quiet"), 0);
  std::string out;
  ASSERT_EQ(
      cli("sweep " + data("tiny_sweep.yaml") + " --out " + cluster + " --slurm --slurm-wait --slurm-shards 2", &out), 0)
      << out;
  const std::string sql =
      "SELECT run_id, status, unknown_cells_final, views_fscore_5mm, model_chamfer_m FROM runs ORDER BY run_id";
  auto merged = query(cluster + "/shards/shard-0-of-2.sqlite", sql);
  for (auto& r : query(cluster + "/shards/shard-1-of-2.sqlite", sql)) merged.push_back(r);
  std::sort(merged.begin(), merged.end());
  EXPECT_EQ(merged, query(local + "/results.sqlite", sql));
  ASSERT_EQ(cli("report " + cluster + " --no-plots", &out), 0) << out;
  EXPECT_NE(out.find("| gaussian | 2 |"), std::string::npos) << out;
}

// A file that is no sweep database is refused, naming what it lacks, and nothing is written
// (SQLite reads a double-quoted name that is no column as a string: it would have reported zeros).
TEST(Report, AFileThatIsNoSweepDatabaseIsRefusedNotReadAsZeros) {
  for (const auto& [tables, lacks] : std::vector<std::pair<std::string, std::string>>{
           {"CREATE TABLE runs(run_id TEXT, params TEXT, unknown_cells_final INTEGER); CREATE TABLE "
            "iterations(run_id TEXT, iteration INTEGER, unknown_after INTEGER, path_length_m REAL)",
            "its runs table lacks status"},
           {"CREATE TABLE runs(run_id TEXT, params TEXT, status TEXT, unknown_cells_final INTEGER)",
            "no iterations table"}}) {
    const std::string dir = test::tempDir("report_none");
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir + "/results.sqlite").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, tables.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
    std::string out;
    EXPECT_EQ(cli("report " + dir + " --no-plots", &out), 2) << out;
    EXPECT_NE(out.find("is not a sweep database: " + lacks), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/report")) << out;
  }
}

// A database written before some report metrics existed stays reportable: those cells read "not
// recorded" (never a 0 or the "n/a" of a run without ground truth), the report says which and
// where, and every other cell is the full database's.
TEST(Report, ADatabaseOfAnEarlierVersionIsReportedWithItsMissingMetricsNotRecorded) {
  const std::string full = test::tempDir("report_full"), old = test::tempDir("report_earlier");
  std::string out;
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + full + " --jobs 2 --quiet", &out), 0) << out;
  fs::copy_file(full + "/results.sqlite", old + "/results.sqlite");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((old + "/results.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "ALTER TABLE runs DROP COLUMN views_fscore_5mm; ALTER TABLE runs DROP COLUMN "
                         "model_chamfer_m; ALTER TABLE iterations DROP COLUMN recall_5mm",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
  ASSERT_EQ(cli("report " + full + " --no-plots", &out), 0) << out;
  ASSERT_EQ(cli("report " + old + " --no-plots", &out), 0) << out;
  EXPECT_NE(out.find("records no views_fscore_5mm, model_chamfer_m, recall_5mm_auc"), std::string::npos) << out;
  // The table's rows, cell by cell.
  const auto table = [](const std::string& dir) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream md(test::readFile(dir + "/report/summary.md"));
    for (std::string line; std::getline(md, line);) {
      if (line.rfind("| ", 0) != 0) continue;
      std::vector<std::string> cells;
      for (std::size_t at = 2, bar; (bar = line.find(" | ", at)) != std::string::npos; at = bar + 3)
        cells.push_back(line.substr(at, bar - at));
      rows.push_back(cells);
    }
    return rows;
  };
  const auto want = table(full), got = table(old);
  ASSERT_EQ(got.size(), 3u) << "the header and the two scorers' rows";
  ASSERT_EQ(want.size(), got.size());
  std::size_t unrecorded = 0;
  for (std::size_t c = 0; c < want[0].size(); ++c) {
    const std::string& name = want[0][c];
    const bool dropped = name.rfind("views_fscore_5mm ", 0) == 0 || name.rfind("model_chamfer_m ", 0) == 0 ||
                         name.rfind("recall_5mm_auc ", 0) == 0;
    for (std::size_t r = 1; r < want.size(); ++r) {
      ASSERT_EQ(got[r].size(), want[r].size());
      if (dropped) {
        EXPECT_EQ(got[r][c], "not recorded") << name;
        EXPECT_NE(want[r][c].find(" ± "), std::string::npos) << name << ": the full database has it";
        ++unrecorded;
      } else {
        EXPECT_EQ(got[r][c], want[r][c]) << name;
      }
    }
  }
  EXPECT_EQ(unrecorded, 6u);
  EXPECT_NE(test::readFile(old + "/report/summary.md")
                .find("`results.sqlite` records no views_fscore_5mm, model_chamfer_m, recall_5mm_auc"),
            std::string::npos);
  // The curves: no recall where none was recorded (empty, not 0), the rest the full database's.
  std::istringstream a(test::readFile(full + "/report/curves.csv")), b(test::readFile(old + "/report/curves.csv"));
  std::string la, lb;
  std::getline(a, la), std::getline(b, lb);
  ASSERT_EQ(la, "group,view,unknown_mean,unknown_sd,recall_5mm_mean,recall_5mm_sd,path_mean,runs");
  ASSERT_EQ(la, lb);
  std::size_t lines = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    const auto fields = [](const std::string& l) {
      std::vector<std::string> f;
      std::istringstream in(l);
      for (std::string x; std::getline(in, x, ',');) f.push_back(x);
      if (!l.empty() && l.back() == ',') f.emplace_back();
      return f;
    };
    const auto fa = fields(la), fb = fields(lb);
    ASSERT_EQ(fa.size(), 8u) << la;
    ASSERT_EQ(fb.size(), 8u) << lb;
    for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(fb[k], k == 4 || k == 5 ? "" : fa[k]) << lb;
    EXPECT_GT(std::stod(fa[4]), 0.0) << la;
    ++lines;
  }
  EXPECT_EQ(lines, 2u) << "one view of two groups";

  // Shards of two versions: a group's cell says over how many of its runs it was taken.
  const std::string mixed = test::tempDir("report_mixed");
  for (const char* shard : {"0/2", "1/2"})
    ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + mixed + " --shard " + shard + " --quiet", &out), 0)
        << out;
  ASSERT_EQ(sqlite3_open((mixed + "/shards/shard-0-of-2.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "ALTER TABLE runs DROP COLUMN views_fscore_5mm", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  ASSERT_EQ(cli("report " + mixed + " --no-plots", &out), 0) << out;
  const auto rows = table(mixed);
  ASSERT_EQ(rows.size(), 3u);
  const auto column = std::find_if(rows[0].begin(), rows[0].end(),
                                   [](const std::string& c) { return c.rfind("views_fscore_5mm ", 0) == 0; });
  ASSERT_NE(column, rows[0].end());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][1], "2") << "each scorer's two seeds, one in each shard";
    const std::string& cell = rows[r][std::size_t(column - rows[0].begin())];
    EXPECT_NE(cell.find(" ± 0 ["), std::string::npos) << cell;  // one run's figure
    EXPECT_NE(cell.find("(recorded by 1 of 2 runs)"), std::string::npos) << cell;
  }
}

// A modeller ablation flies once per seed: the two runs of a seed share one child and one
// flight, and each records the numbers its config gives when run alone.
TEST(Sweep, RunsThatDifferOnlyInTheModellerFlyOnce) {
  const std::string dir = test::tempDir("sweep_modellers");
  std::string out;
  ASSERT_EQ(cli("sweep " + data("modeller_sweep.yaml") + " --out " + dir + " --validate", &out), 0) << out;
  EXPECT_NE(out.find("4 runs, all valid; 2 flights"), std::string::npos) << out;
  ASSERT_EQ(cli("sweep " + data("modeller_sweep.yaml") + " --out " + dir + " --jobs 2", &out), 0) << out;
  std::size_t shared = 0;
  for (std::size_t at = 0; (at = out.find("one flight for 2 runs", at)) != std::string::npos; ++at) ++shared;
  EXPECT_EQ(shared, 4u) << out;
  std::size_t children = 0;
  for (const auto& f : fs::directory_iterator(dir + "/runs")) children += f.path().extension() == ".out";
  EXPECT_EQ(children, 2u) << "one child per flight";
  // A shard takes whole flights: shard 0 of 3 holds both runs of seed 1 (every third run would be
  // seed 1 gicp and seed 2 none).
  const std::string half = test::tempDir("sweep_modellers_shard");
  ASSERT_EQ(cli("sweep " + data("modeller_sweep.yaml") + " --out " + half + " --shard 0/3 --quiet", &out), 0) << out;
  EXPECT_EQ(query(half + "/shards/shard-0-of-3.sqlite", "SELECT run_id FROM runs").size(), 2u);
  EXPECT_EQ(query(half + "/shards/shard-0-of-3.sqlite", "SELECT DISTINCT seed FROM runs").size(), 1u)
      << "the two runs of one flight";
  const auto rows =
      query(dir + "/results.sqlite", "SELECT run_id, status, ax_modeler_method FROM runs ORDER BY run_id");
  ASSERT_EQ(rows.size(), 4u);
  const auto summary = [](const std::string& run) {
    std::ifstream js(run + "/summary.json");
    return nlohmann::json::parse(js);
  };
  for (const auto& r : rows) {
    EXPECT_EQ(r[1], "success") << r[0];
    const auto j = summary(dir + "/runs/" + r[0]);
    if (r[2] == "none") {
      EXPECT_EQ(j["pose_error"]["refined_m"], j["pose_error"]["prior_m"]) << "none keeps the prior";
    }
    // The run alone, from the config its folder records: the same numbers.
    const std::string alone = dir + "/alone_" + r[0];
    ASSERT_EQ(cli("--log-level warn run " + dir + "/runs/" + r[0] + "/config.resolved.yaml --out " + alone, &out), 0)
        << out;
    const auto a = summary(alone);
    for (const char* key : {"model", "pose_error", "registration", "views", "iterations"}) {
      auto x = j[key], y = a[key];
      if (x.is_array())  // the iterations' timings apart
        for (auto* it : {&x, &y})
          for (auto& row : *it)
            for (const char* t : {"t_score_s", "t_optimize_s", "t_plan_s", "t_execute_s", "t_map_s"}) row.erase(t);
      EXPECT_EQ(x, y) << r[0] << " " << key;
    }
  }
}

// Options for a sweep whose runs' program is `script` (a shell script written to dir/program):
// its children and the arguments they get, without flying anything.
SweepOptions withProgram(const std::string& dir, const std::string& script, int jobs) {
  const std::string program = dir + "/program";
  { std::ofstream(program) << script; }
  fs::permissions(program, fs::perms::owner_all);
  SweepOptions opt;
  opt.out_dir = dir + "/out";
  opt.program = program;
  opt.jobs = jobs;
  opt.quiet = true;
  return opt;
}

TEST(Sweep, EachRunStartsWithMallocOnHugePagesUnlessTheEnvironmentSaysOtherwise) {
  using Env = std::vector<std::string>;
  const char* plain[] = {"PATH=/usr/bin", nullptr};
  EXPECT_EQ(childEnvironment(plain), (Env{"PATH=/usr/bin", "GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}));
  const char* other[] = {"GLIBC_TUNABLES=glibc.malloc.arena_max=2", "HOME=/h", nullptr};
  EXPECT_EQ(childEnvironment(other),
            (Env{"GLIBC_TUNABLES=glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1", "HOME=/h"}));
  const char* empty[] = {"GLIBC_TUNABLES=", nullptr};
  EXPECT_EQ(childEnvironment(empty), (Env{"GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}));
  const char* off[] = {"GLIBC_TUNABLES=glibc.malloc.hugetlb=0", nullptr};
  EXPECT_EQ(childEnvironment(off), (Env{"GLIBC_TUNABLES=glibc.malloc.hugetlb=0"})) << "the user's choice stands";

  // A run's process gets it: a program that writes its environment in place of `vantage run`.
  const SweepOptions opt =
      withProgram(test::tempDir("sweep_environment"), "#!/bin/sh\necho \"tunables=[$GLIBC_TUNABLES]\"\nexit 1\n", 1);
  const SweepPlan plan = loadSweep(data("modeller_sweep.yaml"), test::registry());
  const SweepOutcome outcome = runSweep(plan, opt);
  EXPECT_EQ(outcome.failed, 4u) << "the program writes no summary";
  std::size_t seen = 0;
  for (const auto& f : fs::directory_iterator(opt.out_dir + "/runs"))
    if (f.path().extension() == ".out") {
      EXPECT_NE(test::readFile(f.path().string()).find("glibc.malloc.hugetlb=1"), std::string::npos) << f.path();
      ++seen;
    }
  EXPECT_EQ(seen, 2u) << "one child per flight";
}

TEST(Sweep, SeveralSweepsShareOnePoolOfJobs) {
  // Each run's program notes its start, then waits (at most 20 s) until two runs have started.
  // With one pool of two jobs the one-run sweep's child and the next sweep's first run side by
  // side; sweep after sweep, the first would wait alone.
  const std::string dir = test::tempDir("sweep_pool");
  const std::string log = dir + "/starts.log";
  const SweepOptions wait_for_two =
      withProgram(dir,
                  "#!/bin/sh\necho start >> " + log + "\ni=0\nwhile [ \"$(grep -c start " + log +
                      ")\" -lt 2 ]; do\n  i=$((i+1)); [ $i -gt 400 ] && { echo alone >> " + log +
                      "; exit 1; }\n  sleep 0.05\ndone\necho together >> " + log + "\nexit 1\n",
                  2);
  { std::ofstream(dir + "/one.yaml") << "name: one\nbase: " << VANTAGE_SOURCE_DIR << "/configs/thesis.yaml\n"; }
  const std::vector<SweepPlan> plans = {loadSweep(dir + "/one.yaml", test::registry()),
                                        loadSweep(data("modeller_sweep.yaml"), test::registry())};
  std::vector<SweepOptions> options(2, wait_for_two);
  for (std::size_t i = 0; i < 2; ++i) options[i].out_dir = dir + "/out/" + plans[i].name;
  const std::vector<SweepOutcome> outcomes = runSweeps(plans, options);
  ASSERT_EQ(outcomes.size(), 2u);
  EXPECT_EQ(outcomes[0].total, 1u);
  EXPECT_EQ(outcomes[0].failed, 1u) << "the program writes no summary";
  EXPECT_EQ(outcomes[1].failed, 4u);
  EXPECT_EQ(outcomes[1].database, options[1].out_dir + "/results.sqlite");
  EXPECT_EQ(query(outcomes[0].database, "SELECT run_id FROM runs").size(), 1u) << "each sweep in its own database";
  EXPECT_EQ(query(outcomes[1].database, "SELECT run_id FROM runs").size(), 4u);
  const std::string starts = test::readFile(log);
  EXPECT_EQ(starts.find("alone"), std::string::npos) << starts;
  EXPECT_NE(starts.find("together"), std::string::npos) << starts;

  // Two sweeps into one folder: refused before anything runs.
  options[1].out_dir = options[0].out_dir;
  EXPECT_THROW(runSweeps(plans, options), ConfigError);
}

TEST(Sweep, SweepsInOnePoolRecordWhatEachRecordsAlone) {
  const std::string dir = test::tempDir("sweep_pool_cli");
  std::string out;
  const std::string pool =
      "sweep " + data("tiny_sweep.yaml") + " " + data("modeller_sweep.yaml") + " --out " + dir + "/pool --jobs 2";
  ASSERT_EQ(cli(pool + " --validate", &out), 0) << out;
  EXPECT_NE(out.find("tiny: 4 runs, all valid, into " + dir + "/pool/tiny"), std::string::npos) << out;
  EXPECT_NE(out.find("modellers: 4 runs, all valid"), std::string::npos) << out;
  ASSERT_EQ(cli(pool + " --quiet --report", &out), 0) << out;
  EXPECT_NE(out.find("tiny: 4 runs: 4 succeeded, 0 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("modellers: 4 runs: 4 succeeded, 0 failed"), std::string::npos) << out;
  // Each sweep's report, written by the pool: what `vantage report` writes from the database.
  EXPECT_NE(out.find("; report " + dir + "/pool/tiny/report/"), std::string::npos) << out;
  const std::string pooled = test::readFile(dir + "/pool/modellers/report/summary.md");
  EXPECT_NE(pooled.find("gicp"), std::string::npos) << pooled;
  ASSERT_EQ(cli("report " + dir + "/pool/modellers --no-plots", &out), 0) << out;
  EXPECT_EQ(test::readFile(dir + "/pool/modellers/report/summary.md"), pooled);
  ASSERT_EQ(cli("sweep " + data("tiny_sweep.yaml") + " --out " + dir + "/alone --jobs 2 --quiet", &out), 0) << out;
  const auto ids = query(dir + "/alone/results.sqlite", "SELECT run_id FROM runs ORDER BY run_id");
  ASSERT_EQ(ids, query(dir + "/pool/tiny/results.sqlite", "SELECT run_id FROM runs ORDER BY run_id"));
  ASSERT_EQ(ids.size(), 4u);
  const auto numbers = [](const std::string& run) {
    nlohmann::json j = nlohmann::json::parse(test::readFile(run + "/summary.json"));
    j.erase("wall_time_s");
    for (auto& row : j["iterations"])
      for (const char* t : {"t_score_s", "t_optimize_s", "t_plan_s", "t_execute_s", "t_map_s"}) row.erase(t);
    return j;
  };
  for (const auto& id : ids)
    EXPECT_EQ(numbers(dir + "/pool/tiny/runs/" + id[0]), numbers(dir + "/alone/runs/" + id[0])) << id[0];
  // Resumable as one sweep is: a second call finds every run recorded.
  ASSERT_EQ(cli(pool + " --quiet", &out), 0) << out;
  EXPECT_NE(out.find("tiny: 4 runs: 0 succeeded, 0 failed, 4 already recorded"), std::string::npos) << out;
  EXPECT_NE(out.find("modellers: 4 runs: 0 succeeded, 0 failed, 4 already recorded"), std::string::npos) << out;
}

TEST(Sweep, AReportThatFailsIsNamedAfterTheRunsAreRecorded) {
  // The pool's report child is the sweep's own program: one that fails on `report` (and writes
  // no summary for a run).
  SweepOptions opt = withProgram(test::tempDir("sweep_report_fails"),
                                 "#!/bin/sh\nfor a in \"$@\"; do [ \"$a\" = report ] && { echo 'no plots today' >&2; "
                                 "exit 2; }; done\nexit 1\n",
                                 2);
  opt.report = true;
  const SweepOutcome o = runSweep(loadSweep(data("modeller_sweep.yaml"), test::registry()), opt);
  EXPECT_EQ(o.failed, 4u);
  EXPECT_EQ(query(o.database, "SELECT run_id FROM runs").size(), 4u) << "the runs are recorded all the same";
  EXPECT_FALSE(o.reported);
  EXPECT_EQ(o.report_error, "no plots today");
  EXPECT_EQ(test::readFile(opt.out_dir + "/report.out"), "no plots today\n");
}
