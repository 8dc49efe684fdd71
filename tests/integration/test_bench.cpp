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
  // The second peer walks the same cells in the same order (OpenVDB's DDA over a grid of the
  // same map): the same scores to the last bit but for summation order.
  EXPECT_EQ(j["openvdb"]["views"], 6000);
  EXPECT_LT(j["openvdb"]["max_rel_diff"].get<double>(), 1e-9);
  EXPECT_GT(j["openvdb"]["ratio"].get<double>(), 0);
  EXPECT_GT(j["openvdb"]["grid_mib"].get<double>(), 0);
  // (d) the visibility-weighted kernel leaping through space of one probability scores as it does
  // walking every cell, in fewer steps (measured 311 M against 677 M).
  EXPECT_LT(j["visibility"]["max_rel_diff"].get<double>(), 1e-12);
  EXPECT_LT(j["visibility"]["leap_voxel_steps"].get<double>(), 0.6 * j["visibility"]["walk_voxel_steps"].get<double>());
  EXPECT_GT(j["visibility"]["ratio"].get<double>(), 0);
}

// A short mission (one view) twice: every stage is reported, the medians add up to the total,
// and the two runs in one process give the same figures.
TEST(Bench, MissionReportsEveryStageAndTheSameNumbersEachRun) {
  std::string yaml = vantage::test::readFile(vantage::test::sourcePath("configs/thesis.yaml"));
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

// Five scale points, each beside OctoMap's way and OpenVDB's: the same map, the same scores, four times the
// rays at half the pixel step, a snapshot that holds the views, and the memory the report gives
// is the snapshot's cells at two floats each.
TEST(Bench, ScaleReportsEveryPointBesideOctoMap) {
  const auto [out, status] =
      runCli("bench scale --json --resolutions 0.05 --targets 0.3 2 --ray-steps 10 5 --reference-views 2");
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  const auto& p = j["points"];
  ASSERT_EQ(p.size(), 5u);
  const char* varies[] = {"resolution", "target", "target", "rays", "rays"};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i]["varies"], varies[i]);
    EXPECT_TRUE(p[i]["map_update"]["same_map"].get<bool>()) << i;
    EXPECT_GT(p[i]["map_update"]["points"].get<int>(), 100000) << i;
    EXPECT_LT(p[i]["view"]["max_rel_diff"].get<double>(), 1e-3) << i;
    EXPECT_EQ(p[i]["view"]["octomap_views"], 2);
    EXPECT_GT(p[i]["view"]["ratio"].get<double>(), 0) << i;
    EXPECT_LT(p[i]["view"]["openvdb_max_rel_diff"].get<double>(), 1e-9) << i;
    EXPECT_GT(p[i]["view"]["openvdb_ratio"].get<double>(), 0) << i;
    EXPECT_LT(p[i]["view"]["sparse_max_rel_diff"].get<double>(), 1e-9) << i;
    EXPECT_GT(p[i]["memory_mib"]["sparse_snapshot"].get<double>(), 0) << i;
    const double cells = p[i]["snapshot_cells"].get<double>();
    EXPECT_DOUBLE_EQ(p[i]["memory_mib"]["snapshot"].get<double>(), cells * 8 / (1 << 20)) << i;
  }
  EXPECT_EQ(p[3]["rays"], nlohmann::json::array({64, 48}));
  EXPECT_EQ(p[4]["rays"], nlohmann::json::array({128, 96}));
  const double more_rays = p[4]["view"]["rays"].get<double>() / p[3]["view"]["rays"].get<double>();
  EXPECT_GT(more_rays, 3.5);
  EXPECT_LT(more_rays, 4.5);
  // The snapshot holds the ring of views (radius w + 1 m) and the target's height, each with the
  // 0.5 m margin either side: at least (2 (w + 1) + 1) / 0.05 cells across, (w + 1) / 0.05 high.
  EXPECT_GE(p[1]["snapshot_cells"].get<double>(), 72.0 * 72.0 * 26.0);    // w = 0.3 m
  EXPECT_GE(p[2]["snapshot_cells"].get<double>(), 140.0 * 140.0 * 60.0);  // w = 2 m
  EXPECT_GT(j["peak_rss_mib"].get<double>(), 0);
}
