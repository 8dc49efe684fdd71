// `vantage bench eval --json` runs and reports what docs/performance.md promises. Speed is not
// asserted here (shared, noisy machines); the benchmark's own ratios are in the docs.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

TEST(Bench, EvalReportsTheSweepWithEqualScores) {
  const std::string cmd = std::string(VANTAGE_CLI) + " bench eval --json --reference-views 40";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  ASSERT_EQ(::pclose(p), 0) << out;
  const auto j = nlohmann::json::parse(out);
  for (const char* k : {"reference_s_per_view", "fast_s_per_view", "ratio", "sweep_s", "threads", "max_rel_diff"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["sweep_views"], 65856);
  EXPECT_LT(j["max_rel_diff"].get<double>(), 1e-3);
  EXPECT_TRUE(j["map_update"]["same_map"].get<bool>());
  EXPECT_GT(j["map_update"]["points"].get<int>(), 150000);
}
