// The `vantage` command as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_support.hpp"
#include "vantage/version.hpp"

namespace {
struct Result {
  int code;
  std::string out;
};
Result cli(const std::string& args) {
  const std::string cmd = std::string(VANTAGE_CLI) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = ::pclose(p);
  return {WEXITSTATUS(status), out};
}
}  // namespace

TEST(Cli, HelpAndVersion) {
  const Result r = cli("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"run", "validate", "plugins", "describe"}) EXPECT_NE(r.out.find(sub), std::string::npos);
  EXPECT_EQ(cli("run --help").code, 0);
  EXPECT_NE(cli("--version").out.find(VANTAGE_VERSION_STRING), std::string::npos);
  EXPECT_NE(cli("").code, 0);  // a subcommand is required
}

TEST(Cli, ValidateReportsErrorsWithLocation) {
  EXPECT_EQ(cli("validate " + vantage::test::sourcePath("configs/thesis.yaml")).code, 0);
  const Result bad = cli("validate " + std::string(VANTAGE_TEST_DATA_DIR) + "/bad_configs/out_of_range.yaml");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("out_of_range.yaml:3:10: scorer.sigma = -0.1. Violated constraint"), std::string::npos)
      << bad.out;
  const Result set = cli("validate " + vantage::test::sourcePath("configs/thesis.yaml") + " --set scorer.type=nope");
  EXPECT_EQ(set.code, 2);
  EXPECT_NE(set.out.find("unknown scorer 'nope'; available: "), std::string::npos) << set.out;
  const Result printed = cli("validate " + vantage::test::sourcePath("configs/thesis.yaml") + " --print --set seed=4");
  EXPECT_NE(printed.out.find("seed: 4"), std::string::npos);
}

TEST(Cli, PluginsAndDescribe) {
  const Result list = cli("plugins --json");
  ASSERT_EQ(list.code, 0) << list.out;
  const auto j = nlohmann::json::parse(list.out);
  bool found = false;
  for (const auto& p : j["scorer"])
    if (p["name"] == "gaussian") {
      found = true;
      EXPECT_EQ(p["parameters"][1]["name"], "sigma");
      EXPECT_EQ(p["parameters"][1]["default"], "0.1");
    }
  EXPECT_TRUE(found);
  const Result d = cli("describe hill_climb");
  EXPECT_EQ(d.code, 0);
  EXPECT_NE(d.out.find("step_m (double, m) = 0.1"), std::string::npos) << d.out;
  EXPECT_NE(cli("describe map").out.find("resolution_m"), std::string::npos);
  const Result none = cli("describe nothing_like_it");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.out.find("no plugin named 'nothing_like_it'; available:"), std::string::npos);
}

TEST(Cli, RunWritesTheRunDirectory) {
  const std::string dir = vantage::test::tempDir("cli_run");
  const Result r = cli("--log-level warn run " + vantage::test::sourcePath("configs/thesis.yaml") + " --out " + dir +
                       " --seed 3 --set termination.max_views=1 --set output.save_clouds=false");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("unknown target cells"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  EXPECT_EQ(r.out.find("[info]"), std::string::npos) << "--log-level warn hides info lines";
  const Result missing = cli("run /no/such/config.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("/no/such/config.yaml: cannot open config file"), std::string::npos);
}

// A cross-field constraint a plugin declares is checked before anything runs, with the line and
// both values.
TEST(Cli, ValidateChecksCrossFieldConstraints) {
  const Result r = cli("validate " + std::string(VANTAGE_TEST_DATA_DIR) + "/bad_configs/view_sphere_elevations.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.out.find("view_sphere_elevations.yaml:3:22: initializer.min_elevation_deg = 50, "
                 "initializer.max_elevation_deg = 40. Violated constraint: min_elevation_deg < max_elevation_deg"),
      std::string::npos)
      << r.out;
}

// A corrupt library in the plugin path costs only itself: listing and running still work, and
// the broken file is named in a warning.
TEST(Cli, ACorruptPluginLibraryIsNamedAndSkipped) {
  const std::string dir = vantage::test::tempDir("cli_corrupt_plugin");
  {
    std::ofstream junk(dir + "/vantage_scorer_broken.so", std::ios::binary);
    junk << "\x7f"
         << "ELF\x02\x01 truncated";
  }
  const Result list = cli("--plugin-path " + dir + " plugins");
  EXPECT_EQ(list.code, 0) << list.out;
  EXPECT_NE(list.out.find("skipped plugin library '" + dir + "/vantage_scorer_broken.so'"), std::string::npos)
      << list.out;
  EXPECT_NE(list.out.find("gaussian"), std::string::npos);
  const std::string out = vantage::test::tempDir("cli_corrupt_plugin_run");
  const Result run =
      cli("--plugin-path " + dir + " --log-level warn run " + vantage::test::sourcePath("configs/thesis.yaml") +
          " --out " + out + " --set termination.max_views=1 --set output.save_clouds=false --set modeler.method=none");
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("vantage_scorer_broken.so"), std::string::npos) << run.out;
  const Result use = cli("--plugin-path " + dir + " validate " + vantage::test::sourcePath("configs/thesis.yaml") +
                         " --set scorer=broken");
  EXPECT_EQ(use.code, 2);
  EXPECT_NE(use.out.find("vantage_scorer_broken.so' was skipped"), std::string::npos) << use.out;
}

namespace {
// Starts `vantage ARGS...` in the background; its output goes to `log`.
pid_t start(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::vector<std::string> all = {VANTAGE_CLI};
    all.insert(all.end(), args.begin(), args.end());
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execv(VANTAGE_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

bool fileContains(const std::string& file, const std::string& text) {
  return vantage::test::readFile(file).find(text) != std::string::npos;
}

// Waits for a file to contain `text`, up to `seconds`.
bool waitForText(const std::string& file, const std::string& text, int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fileContains(file, text)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}
}  // namespace

// SIGINT or SIGTERM during a mission: it stops at the next safe point, writes what it collected
// and a summary saying `interrupted`, and exits 130 / 143.
class Interrupt : public ::testing::TestWithParam<int> {};
TEST_P(Interrupt, StopsCleanlyAndMarksTheRun) {
  const int sig = GetParam();
  const std::string dir = vantage::test::tempDir("cli_interrupt_" + std::to_string(sig));
  const std::string out = dir + "/run", log = dir + "/console.txt";
  const pid_t pid = start({"run", vantage::test::sourcePath("configs/thesis.yaml"), "--out", out, "--set",
                           "termination.max_views=40", "--set", "modeler.method=none"},
                          log);
  ASSERT_TRUE(waitForText(out + "/log.txt", "view 1:", 60)) << "the mission did not get going";
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), sig == SIGINT ? 130 : 143);
  std::ifstream js(out + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["termination"], "interrupted");
  EXPECT_GE(j["iterations"].size(), 1u);
  EXPECT_LT(j["iterations"].size(), 40u);
  EXPECT_EQ(j["main_clouds"].get<int>(), int(j["iterations"].size()));
  for (const char* f : {"iterations.csv", "views.csv", "map_final.bt", "clouds/poses.csv", "config.resolved.yaml"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(out + "/model.ply")) << "an interrupted mission is not modelled";
  for (const auto& e : std::filesystem::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  EXPECT_TRUE(fileContains(log, "interrupted")) << "the console says so";
}
INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return i.param == SIGINT ? "sigint" : "sigterm";
                         });

// A run folder holds one run: a second run into it is refused unless --overwrite, which clears
// it first (no file of the old run stays beside the new one).
TEST(Cli, ReusingARunFolderIsRefusedOrClearedNeverMixed) {
  const std::string dir = vantage::test::tempDir("cli_reuse");
  const std::string config = vantage::test::sourcePath("configs/thesis.yaml");
  ASSERT_EQ(cli("--log-level warn run " + config + " --out " + dir +
                " --set termination.max_views=2 --set modeler.method=none")
                .code,
            0);
  ASSERT_TRUE(std::filesystem::exists(dir + "/clouds/000_help.pcd"));
  const Result again = cli("--log-level warn run " + config + " --out " + dir + " --seed 7");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("already holds files"), std::string::npos) << again.out;
  const Result cleared = cli("--log-level warn run " + config + " --out " + dir +
                             " --overwrite --seed 7 --set termination.max_views=1 --set output.save_clouds=false "
                             "--set modeler.method=none");
  EXPECT_EQ(cleared.code, 0) << cleared.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/clouds")) << "the old run's clouds are gone";
  std::ifstream js(dir + "/summary.json");
  EXPECT_EQ(nlohmann::json::parse(js)["seed"], 7);
  // --overwrite never clears a folder that is not a run.
  const std::string other = vantage::test::tempDir("cli_reuse_other");
  std::ofstream(other + "/thesis.tex") << "precious";
  const Result refused = cli("run " + config + " --out " + other + " --overwrite");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.out.find("clears only a Vantage run folder"), std::string::npos) << refused.out;
  EXPECT_TRUE(std::filesystem::exists(other + "/thesis.tex"));
}

// --variant DIR adds a run on the same flight; its --variant-set may change only the modeller.
TEST(Cli, VariantsChangeOnlyTheModeller) {
  const std::string config = vantage::test::sourcePath("configs/thesis.yaml");
  const std::string dir = vantage::test::tempDir("cli_variants");
  const Result early = cli("run " + config + " --variant-set modeler.method=none --variant " + dir + "/a");
  EXPECT_EQ(early.code, 64) << early.out;
  EXPECT_NE(early.out.find("'modeler.method=none' comes before any --variant"), std::string::npos) << early.out;
  const Result other = cli("run " + config + " --variant " + dir + "/a --variant-set scorer.sigma=0.2");
  EXPECT_EQ(other.code, 64) << other.out;
  EXPECT_NE(other.out.find("may change only the modeller"), std::string::npos) << other.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/a")) << "refused before anything is written";
  const Result bad = cli("run " + config + " --variant " + dir + "/a --variant-set modeler.method=nope");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("modeler.method"), std::string::npos) << bad.out;
  const Result ok =
      cli("--log-level warn run " + config + " --set termination.max_views=1 --set output.save_clouds=false" +
          " --set modeler.mesh=none --variant " + dir + "/gicp --variant " + dir +
          "/none --variant-set modeler.method=none");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("results in           : " + dir + "/gicp"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("results in           : " + dir + "/none"), std::string::npos) << ok.out;
}
