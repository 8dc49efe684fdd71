// `vantage bench eval --json` runs and reports what docs/performance.md promises. Speed is not
// asserted here (shared, noisy machines); the benchmark's own ratios are in the docs.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <utility>

#include "test_support.hpp"

namespace {
// Runs a `vantage` command line; returns its standard output and exit status.
std::pair<std::string, int> runCli(const std::string& args) {
  FILE* p = ::popen((std::string(VANTAGE_CLI) + " " + args).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  return {out, ::pclose(p)};
}
}  // namespace

TEST(Bench, EvalReportsTheSweepWithEqualScores) {
  const auto [out, status] = runCli("bench eval --json --reference-views 40");
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  for (const char* k : {"reference_s_per_view", "fast_s_per_view", "ratio", "sweep_s", "threads", "max_rel_diff"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["sweep_views"], 65856);
  EXPECT_LT(j["max_rel_diff"].get<double>(), 1e-3);
  EXPECT_TRUE(j["map_update"]["same_map"].get<bool>());
  EXPECT_GT(j["map_update"]["points"].get<int>(), 150000);
}

// A short mission (one view) twice: every stage is reported, the medians add up to the total,
// and the two runs in one process give the same figures.
TEST(Bench, MissionReportsEveryStageAndTheSameNumbersEachRun) {
  std::ifstream in(vantage::test::sourcePath("configs/thesis.yaml"));
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string five = "  max_views: 5\n";
  ASSERT_NE(yaml.find(five), std::string::npos);
  yaml.replace(yaml.find(five), five.size(), "  max_views: 1\n");
  const std::string cfg = vantage::test::tempDir("bench_mission") + "/one_view.yaml";
  std::ofstream(cfg) << yaml;
  const auto [out, status] = runCli("--log-level warn bench mission --json --repeats 2 " + cfg);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["repeats"], 2);
  ASSERT_EQ(j["totals_s"].size(), 2u);
  EXPECT_EQ(j["status"], "success");
  EXPECT_TRUE(j["same_numbers"].get<bool>());
  double sum = 0;
  for (const char* stage :
       {"initialize", "score", "optimize", "plan", "execute", "map_update", "model", "evaluate", "write"}) {
    ASSERT_TRUE(j["median_stage_s"].contains(stage)) << stage;
    sum += j["median_stage_s"][stage].get<double>();
  }
  const double total = j["median_total_s"].get<double>();
  EXPECT_GT(total, 0.0);
  // Medians of parts need not add up exactly to the median of wholes; the stages cover the run.
  EXPECT_GT(sum, 0.7 * total);
  EXPECT_LT(sum, 1.3 * total);
  EXPECT_GT(j["model_chamfer_m"].get<double>(), 0.0);
  EXPECT_LT(j["model_chamfer_m"].get<double>(), 0.1);
}
