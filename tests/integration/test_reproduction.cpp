// A reduced reproduction of the thesis' central result (one seed, few steps), labelled slow:
// hill climbing's first-view maximum is within a few percent of the exhaustive maximum over the
// 65,856-view validation set while it evaluates hundreds of times fewer views, and the unknown
// cells fall monotonically.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "vantage/mission.hpp"

using namespace vantage;

namespace {
MissionSummary run(const std::string& config, int views) {
  const MissionConfig cfg = loadConfig(test::sourcePath(config), test::registry(),
                                       {{"termination.max_views", std::to_string(views)},
                                        {"output.save_clouds", "false"},
                                        {"output.save_views", "false"},
                                        {"modeler.use_help_clouds", "false"}});
  RunOptions opt;
  opt.out_dir = test::tempDir("repro_" + cfg.name);
  return runMission(cfg, test::registry(), opt);
}
}  // namespace

TEST(Reproduction, HillClimbingMatchesExhaustiveWithFarFewerViews) {
  const MissionSummary ex = run("configs/thesis_exhaustive.yaml", 2);
  const MissionSummary hc = run("configs/thesis.yaml", 4);
  ASSERT_GE(ex.iterations.size(), 1u);
  ASSERT_GE(hc.iterations.size(), 3u);
  EXPECT_EQ(ex.iterations[0].views_evaluated, 24u + 65856u);
  // Measured (seed 1): both 112,844.8 at the first view; 65,880 against 43 views (1532x).
  EXPECT_GE(hc.iterations[0].max_score, 0.97 * ex.iterations[0].max_score);
  EXPECT_GT(ex.iterations[0].views_evaluated, 300 * hc.iterations[0].views_evaluated);
  for (const auto& s : {ex, hc}) {
    for (std::size_t k = 0; k < s.iterations.size(); ++k) {
      EXPECT_LE(s.iterations[k].unknown_after, s.iterations[k].unknown_before);
      if (k) {
        EXPECT_EQ(s.iterations[k].unknown_before, s.iterations[k - 1].unknown_after);
      }
    }
    EXPECT_LT(s.unknown_cells_final, s.unknown_cells_initial / 2);
  }
}
