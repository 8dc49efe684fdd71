#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "test_support.hpp"
#include "vantage/information.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
// A one-ray camera: a 1 x 1 image whose ray is the optical axis.
test::ContextSpec oneRay() {
  test::ContextSpec spec;
  spec.camera = CameraModel::fromFov(10, 10, 1, 1, 0.1, 3.0);
  spec.camera.ray_step_px = 1;
  // Target box x in [1.0, 1.1], y in [-0.05, 0.05], z in [0.95, 1.05]: the ray along +x at
  // y = 0.0125, z = 1.0125 crosses exactly 4 of its cells, through their centres.
  spec.target = TargetVolume({{1.05, 0, 1.0}, 0.05, 0.1}, 1.0, TargetVolume::Shape::PerAxis);
  return spec;
}
const View kView({0.0, 0.0125, 1.0125}, 0.0, 0.0);
// g(x) = 1/sqrt(2 pi 0.1^2) exp(-(x - 0.5)^2 / (2 0.1^2)).
const double kG05 = 3.989422804;              // g(0.5), an unknown cell
const double kG04 = 3.989422804 * 0.60653;    // g(0.4) = g(0.5) e^-0.5
const double kG09 = 3.989422804 * 3.3546e-4;  // g(0.9) = g(0.5) e^-8
}  // namespace

TEST(Gaussian, UnknownCellsSumToHandValue) {
  WorldModel map;
  test::ContextSpec spec = oneRay();
  const PlanningContext ctx = spec.make(map);
  auto s = test::makeScorer(ctx, "gaussian");
  EXPECT_NEAR(s->score(kView), 4 * kG05, 1e-6);  // 15.957691
}

TEST(Gaussian, RayStopsAtAnOccupiedCellInTheTarget) {
  WorldModel map;
  map.setCell({1.0625, 0.0125, 1.0125}, 0.9);  // third cell of the ray
  map.setCell({1.0125, 0.0125, 1.0125}, 0.4);  // first cell: observed free once
  map.finishEdits();
  test::ContextSpec spec = oneRay();
  const PlanningContext ctx = spec.make(map);
  auto s = test::makeScorer(ctx, "gaussian");
  // g(0.4) + g(0.5) + g(0.9), then the ray ends: the fourth cell is hidden.
  EXPECT_NEAR(s->score(kView), kG04 + kG05 + kG09, 1e-4);
}

TEST(Gaussian, OcclusionOutsideTheTargetStopsTheRay) {
  WorldModel map;
  map.setCell({0.5125, 0.0125, 1.0125}, 0.95);  // an obstacle between camera and target
  map.finishEdits();
  test::ContextSpec spec = oneRay();
  const PlanningContext ctx = spec.make(map);
  auto s = test::makeScorer(ctx, "gaussian");
  EXPECT_DOUBLE_EQ(s->score(kView), 0.0);
  // Below the threshold T = 0.8 the cell does not stop the ray.
  auto lenient = test::makeScorer(ctx, "gaussian", "{occupied_threshold: 0.96}");
  EXPECT_NEAR(lenient->score(kView), 4 * kG05, 1e-6);
}

TEST(Gaussian, ParametersShapeTheKernelAndRangeLimitsRays) {
  WorldModel map;
  test::ContextSpec spec = oneRay();
  const PlanningContext ctx = spec.make(map);
  // k scales, sigma widens: g(0.5) = k / sqrt(2 pi sigma^2).
  auto s = test::makeScorer(ctx, "gaussian", "{k: 2.0, sigma: 0.2}");
  EXPECT_NEAR(s->score(kView), 4 * 2.0 / std::sqrt(2 * kPi * 0.04), 1e-6);
  // A target beyond far_m contributes nothing; one nearer than near_m neither.
  spec.camera.far_m = 1.05;  // only the first 2 cells (x < 1.05) lie in range
  const PlanningContext near_ctx = spec.make(map);
  auto near_far = test::makeScorer(near_ctx, "gaussian");
  EXPECT_NEAR(near_far->score(kView), 2 * kG05, 1e-6);
  spec.camera.far_m = 3.0;
  spec.camera.near_m = 1.2;
  const PlanningContext close_ctx = spec.make(map);
  auto too_close = test::makeScorer(close_ctx, "gaussian");
  EXPECT_DOUBLE_EQ(too_close->score(kView), 0.0);
}

TEST(Gaussian, BatchesAreIndependentOfThreads) {
  WorldModel map;
  for (int i = 0; i < 50; ++i)
    map.setCell({0.05 * (i % 7) - 0.15, 0.04 * (i % 5) - 0.1, 0.9 + 0.01 * i}, i % 3 ? 0.9 : 0.3);
  map.finishEdits();
  test::ContextSpec spec;
  std::vector<View> views;
  for (int i = 0; i < 40; ++i) {
    const double a = 0.157 * i;
    views.emplace_back(Eigen::Vector3d(0.6 * std::cos(a), 0.6 * std::sin(a), 1.3), a + kPi, deg2rad(30));
  }
  spec.threads = 1;
  const PlanningContext ctx1 = spec.make(map);
  auto one = test::makeScorer(ctx1, "gaussian");
  std::vector<double> s1(views.size()), s2(views.size());
  one->scoreBatch(views, s1);
  spec.threads = 2;
  const PlanningContext ctx2 = spec.make(map);
  auto two = test::makeScorer(ctx2, "gaussian");
  two->scoreBatch(views, s2);
  EXPECT_EQ(s1, s2);
  for (double v : s1) EXPECT_GT(v, 0.0);
}

// The kernel memoises g(p) in a 16-slot cache keyed by p's bits: every value it returns must be
// the formula's own for that p, whatever was cached before (4,097 probabilities collide in its
// slots; each is asked for in a shuffled order, three times over).
TEST(Gaussian, TheKernelsMemoReturnsEachProbabilitysOwnValue) {
  GaussianKernel k = GaussianKernel::make(0.45, 0.12, 2.0);
  const double a = 2.0 / std::sqrt(2.0 * kPi * 0.12 * 0.12), b = 1.0 / (2.0 * 0.12 * 0.12);
  std::vector<float> ps;
  for (int i = 0; i <= 4096; ++i) ps.push_back(float(i) / 4096.0f);
  std::mt19937 rng(7);
  int checked = 0;
  for (int pass = 0; pass < 3; ++pass) {
    std::shuffle(ps.begin(), ps.end(), rng);
    for (float p : ps) {
      const double d = double(p) - 0.45;
      ASSERT_EQ(k.cell(0, p, true), a * std::exp(-d * d * b)) << "p = " << p;
      ASSERT_EQ(k.cell(0, p, false), 0.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 4097);
}
