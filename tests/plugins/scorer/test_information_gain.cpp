// Every information-gain scorer on a tiny hand-made map whose gain is computed by hand.
//
// One ray (a 1 x 1 camera looking along +x from (0.9, 0.0125, 1.0125), near 0.1 m) crosses four
// known-free cells (P = 0.2) outside the target, then the target cells
//   c1 = 0.2 (free, observed), c2 = 0.5 (never observed), c3 = 0.9 (occupied), c4 = 0.5 (hidden),
// and stops at c3 (0.9 > T = 0.8). H(p) in bits: H(0.2) = 0.7219281, H(0.5) = 1, H(0.9) = 0.4689956.
// Visibility (paper, 1 - P per cell before): at c1 V0 = 0.8^4 = 0.4096, at c2 V1 = 0.32768, at c3
// V2 = 0.16384. Legacy (P per cell): 0.2^4 = 0.0016, 0.00032, 0.00016.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "vantage/information.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
struct OneRay {
  WorldModel map;
  test::ContextSpec spec;
  const View view{Eigen::Vector3d(0.9, 0.0125, 1.0125), 0.0, 0.0};
  OneRay() {
    for (int i = 0; i < 4; ++i) map.setCell({0.9125 + 0.025 * i, 0.0125, 1.0125}, 0.2);
    map.setCell({1.0125, 0.0125, 1.0125}, 0.2);
    map.setCell({1.0625, 0.0125, 1.0125}, 0.9);
    map.finishEdits();
    spec.camera = CameraModel::fromFov(10, 10, 1, 1, 0.1, 3.0);
    spec.camera.ray_step_px = 1;
    spec.target = TargetVolume({{1.05, 0, 1.0}, 0.05, 0.1}, 1.0, TargetVolume::Shape::PerAxis);
  }
  /// The score of `view` with the UAV at `uav_at` (where travel costs are measured from).
  double score(const std::string& name, const std::string& yaml = "{}", const View& uav_at = View()) {
    PlanningContext ctx = spec.make(map);
    ctx.setUavView(uav_at);
    return test::makeScorer(ctx, name, yaml)->score(view);
  }
};
const double H02 = 0.7219280949, H09 = 0.4689955936;
}  // namespace

TEST(InformationGain, Entropy) {
  OneRay w;  // H(c1) + H(c2) + H(c3), no visibility: 0.7219281 + 1 + 0.4689956
  EXPECT_NEAR(w.score("entropy"), 2.1909236885, 1e-5);
}

TEST(InformationGain, OcclusionAwareWithBothVisibilities) {
  OneRay w;  // V0 H(c1) + V1 H(c2) + V2 H(c3) = 0.2957017 + 0.32768 + 0.0768402
  EXPECT_NEAR(w.score("occlusion_aware"), 0.4096 * H02 + 0.32768 + 0.16384 * H09, 1e-5);
  EXPECT_NEAR(w.score("occlusion_aware"), 0.7002219857, 1e-5);
  // Legacy: 0.0016 H(c1) + 0.00032 + 0.00016 H(c3)
  EXPECT_NEAR(w.score("occlusion_aware", "{visibility: legacy}"), 0.0015501242, 1e-7);
}

// The same ray from 0.5 m farther back: 20 more cells, never observed (P 0.5), which the
// visibility gains leap through (uniform space, Clearance::Uniform); each halves the visibility
// (legacy: P = 0.5 too), so every visibility-weighted score is the one above times 2^-20.
TEST(InformationGain, VisibilityGainsLeapingThroughUnknownSpaceScaleByTheirFactors) {
  OneRay near, far;
  const View back(near.view.position_m - Eigen::Vector3d(0.5, 0, 0), 0.0, 0.0);
  const auto scoreFrom = [](OneRay& w, const View& v, const std::string& name, const std::string& yaml) {
    const PlanningContext ctx = w.spec.make(w.map);
    return test::makeScorer(ctx, name, yaml)->score(v);
  };
  for (const char* name : {"occlusion_aware", "unobserved_voxel", "rear_side_voxel", "rear_side_entropy"})
    for (const char* yaml : {"{}", "{visibility: legacy}"}) {
      const double a = scoreFrom(near, near.view, name, yaml), b = scoreFrom(far, back, name, yaml);
      ASSERT_GT(a, 0.0) << name << " " << yaml;
      EXPECT_DOUBLE_EQ(b, a * std::ldexp(1.0, -20)) << name << " " << yaml;
    }
  // Entropy counts no visibility: the same from either place.
  EXPECT_DOUBLE_EQ(scoreFrom(far, back, "entropy", "{}"), scoreFrom(near, near.view, "entropy", "{}"));
}

// The memo returns each probability's own entropy, whatever came before it.
TEST(InformationGain, TheEntropyMemoReturnsEachProbabilitysOwnValue) {
  ProbabilityMemo memo;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 4096; i >= 0; i -= 7) {
      const float p = float(i) / 4096.0f;
      ASSERT_EQ(memo(p, occupancyEntropy), occupancyEntropy(p)) << p;
    }
}

TEST(InformationGain, UnobservedVoxel) {
  OneRay w;  // only c2 is unknown and reached: V1
  EXPECT_NEAR(w.score("unobserved_voxel"), 0.32768, 1e-5);
  EXPECT_NEAR(w.score("unobserved_voxel", "{visibility: legacy}"), 0.00032, 1e-7);
}

TEST(InformationGain, RearSideVoxelAndEntropy) {
  OneRay w;  // c2 is unknown right in front of the surface c3: V1; its run's entropy: V1 * H(0.5)
  EXPECT_NEAR(w.score("rear_side_voxel"), 0.32768, 1e-5);
  EXPECT_NEAR(w.score("rear_side_entropy"), 0.32768, 1e-5);
  // Observe c2 (free): no unknown cell precedes the surface any more.
  w.map.setCell({1.0375, 0.0125, 1.0125}, 0.3);
  w.map.finishEdits();
  EXPECT_DOUBLE_EQ(w.score("rear_side_voxel"), 0.0);
  EXPECT_DOUBLE_EQ(w.score("rear_side_entropy"), 0.0);
}

TEST(InformationGain, ProximityCount) {
  OneRay w;  // c2 is unknown, 0.025 m from the occupied c3: V1 (1 - 0.025 / 0.1) = 0.32768 * 0.75
  EXPECT_NEAR(w.score("proximity_count"), 0.24576, 1e-5);
  EXPECT_NEAR(w.score("proximity_count", "{max_distance_m: 0.05}"), 0.32768 * 0.5, 1e-5);
  EXPECT_DOUBLE_EQ(w.score("proximity_count", "{max_distance_m: 0.02}"), 0.0);  // too far
}

TEST(InformationGain, AverageEntropy) {
  OneRay w;  // the ray ends on the surface c3: (H(c1) + H(c2) + H(c3)) / 3
  EXPECT_NEAR(w.score("average_entropy"), 2.1909236885 / 3.0, 1e-5);
}

// Two rays one cell apart in z (a 1 x 2 camera at a cell boundary, rays 1e-4 rad apart): the
// upper ray meets an unknown cell next to a surface (the occlusion plane), the lower one a
// surface seen from free space. Shares 1/2 and 1/2; the area factor of x = 0.5 is 0.68359375
// for both alpha = 0.2 (falling branch) and alpha = 0.8 (rising branch).
TEST(InformationGain, AreaFactor) {
  WorldModel map;
  for (int i = 0; i < 4; ++i)
    for (double z : {0.9875, 1.0125}) map.setCell({0.9125 + 0.025 * i, 0.0125, z}, 0.2);
  map.setCell({1.0125, 0.0125, 1.0125}, 0.2);  // upper row: c1 free, c2 unknown, c3 surface
  map.setCell({1.0625, 0.0125, 1.0125}, 0.9);
  map.setCell({1.0125, 0.0125, 0.9875}, 0.9);  // lower row: c1 surface
  map.finishEdits();
  test::ContextSpec spec;
  spec.camera = CameraModel::fromFov(10, 10, 1, 2, 0.1, 3.0);
  spec.camera.fy = 1e4;  // rays at v = 0.5 and 1.5: directions -1e-4 and +1e-4 in y (image down)
  spec.camera.ray_step_px = 1;
  spec.target = TargetVolume({{1.05, 0, 1.0}, 0.05, 0.1}, 1.0, TargetVolume::Shape::PerAxis);
  const PlanningContext ctx = spec.make(map);
  auto s = test::makeScorer(ctx, "area_factor");
  const double f = 0.68359375;
  EXPECT_NEAR(s->score(View({0.9, 0.0125, 1.0}, 0.0, 0.0)), 2 * f, 1e-9);
}

TEST(Robust, ZeroErrorEqualsTheInnerScorerAndQuantilesOrder) {
  OneRay w;
  const double inner = w.score("gaussian");
  EXPECT_NEAR(w.score("robust", "{position_sigma_m: 0, yaw_sigma_deg: 0, samples: 4}"), inner, 1e-9);
  // With an error, the quantile 0 (worst arrival) <= the mean <= the quantile 1 (best arrival).
  const double lo = w.score("robust", "{position_sigma_m: 0.02, yaw_sigma_deg: 1, statistic: quantile, quantile: 0}");
  const double mean = w.score("robust", "{position_sigma_m: 0.02, yaw_sigma_deg: 1}");
  const double hi = w.score("robust", "{position_sigma_m: 0.02, yaw_sigma_deg: 1, statistic: quantile, quantile: 1}");
  EXPECT_LE(lo, mean);
  EXPECT_LE(mean, hi);
  EXPECT_LT(lo, hi);
  // Reproducible from the seed; the inner scorer's parameters pass through.
  EXPECT_EQ(mean, w.score("robust", "{position_sigma_m: 0.02, yaw_sigma_deg: 1}"));
  EXPECT_NEAR(w.score("robust", "{inner: {type: gaussian, k: 2}, position_sigma_m: 0, yaw_sigma_deg: 0}"), 2 * inner,
              1e-9);
  EXPECT_NEAR(w.score("robust", "{inner: entropy, position_sigma_m: 0, yaw_sigma_deg: 0}"), 2.1909236885, 1e-5);
}

TEST(TravelCost, DifferenceAndExponential) {
  OneRay w;
  const View uav({0.9, 2.0125, 1.0125}, 0, 0);  // 2 m from the view
  const double gain = w.score("gaussian");
  EXPECT_NEAR(w.score("travel_cost", "{form: difference, lambda: 0.5}", uav), gain - 0.5 * 2.0, 1e-9);
  EXPECT_NEAR(w.score("travel_cost", "{form: exponential, lambda: 0.5}", uav), gain * std::exp(-1.0), 1e-9);
}
