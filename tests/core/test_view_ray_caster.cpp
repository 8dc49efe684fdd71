// The fast traversal engine against the reference (OctoMap key rays, full range) on random maps
// and views, for every ray-casting scorer (every scorer declaring the shared `engine` parameter).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "test_support.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/view_ray_caster.hpp"

using namespace vantage;

namespace {
std::vector<std::string> rayCastingScorers() {
  std::vector<std::string> out;
  for (const auto* p : test::registry().plugins(Role::Scorer))
    if (p->schema.find("engine")) out.push_back(p->name);
  return out;
}

// A random map around the 0.3 m target cube at (0, 0, 1): occupied blobs inside and around it,
// free and unknown cells in between, and a few off-grid target boxes.
void randomMap(WorldModel& map, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  std::uniform_real_distribution<double> pr(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    // One draw per statement: the order in which a call's arguments are evaluated is unspecified
    // (GCC and clang differ), and with it the map.
    const double x = u(rng), y = u(rng), z = 1.0 + u(rng);
    const Eigen::Vector3d p(x, y, z);
    const double roll = pr(rng);
    map.setCell(p, roll < 0.12 ? 0.9 + 0.05 * pr(rng) : roll < 0.6 ? 0.2 + 0.2 * pr(rng) : 0.55 + 0.2 * pr(rng));
  }
  map.finishEdits();
}

std::vector<View> randomViews(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> az(-kPi, kPi), rad(0.45, 1.3), hz(0.7, 1.6), jitter(-0.3, 0.3);
  std::vector<View> views;
  for (int i = 0; i < n; ++i) {
    const double a = az(rng), r = rad(rng), h = hz(rng), yaw_jitter = jitter(rng), tilt_jitter = jitter(rng);
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), h);
    const Eigen::Vector3d to = Eigen::Vector3d(0, 0, 1) - p;
    views.emplace_back(p, std::atan2(to.y(), to.x()) + yaw_jitter,
                       std::atan2(-to.z(), to.head<2>().norm()) + tilt_jitter);
  }
  return views;
}
}  // namespace

class EngineEquality : public ::testing::TestWithParam<std::string> {};

TEST_P(EngineEquality, FastEqualsReference) {
  std::mt19937 rng(2024);
  double worst = 0.0;
  int edge_cases = 0, compared = 0;
  for (int m = 0; m < (test::kSanitized ? 1 : 4); ++m) {
    WorldModel map;
    randomMap(map, rng);
    test::ContextSpec spec;
    if (m % 2)
      spec.target =
          TargetVolume({{0.013, -0.007, 1.004}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);  // off the cell grid
    const PlanningContext ctx = spec.make(map);
    auto fast = test::makeScorer(ctx, GetParam(), test::withRequired(Role::Scorer, GetParam(), "{engine: fast}"));
    auto ref = test::makeScorer(ctx, GetParam(), test::withRequired(Role::Scorer, GetParam(), "{engine: reference}"));
    // The reference engine under the sanitizers costs about a second per view: fewer there.
    const auto views = randomViews(rng, test::kSanitized ? 12 : 40);
    std::vector<double> a(views.size()), b(views.size());
    fast->scoreBatch(views, a);
    ref->scoreBatch(views, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const double rel = std::abs(a[i] - b[i]) / std::max(1e-9, std::max(std::abs(a[i]), std::abs(b[i])));
      worst = std::max(worst, rel);
      edge_cases += rel > 1e-9;
      ++compared;
    }
  }
  // Measured: most views agree to 1e-12; where a ray runs through a cell edge or corner the two
  // traversals may step into different neighbours, which moves single cells of single rays.
  std::cout << "[ measured ] " << GetParam() << ": largest relative difference " << worst << " (" << edge_cases
            << " of " << compared << " views above 1e-9)\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_LE(edge_cases * 10, compared);
}

INSTANTIATE_TEST_SUITE_P(AllRayCastingScorers, EngineEquality, ::testing::ValuesIn(rayCastingScorers()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(ViewRayCaster, CullingKeepsEveryRayThatSeesTheTarget) {
  // Counting kernel: rays cast with culling equal rays whose slab test passes over all pixels.
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  ViewRayCaster caster;
  caster.configure(ctx.camera(), 10, 0.8, ctx.target().box());
  ViewRayCaster reference;
  reference.configure(ctx.camera(), 10, 0.8, ctx.target().box(), ViewRayCaster::Engine::Reference);
  std::mt19937 rng(9);
  const auto views = randomViews(rng, test::kSanitized ? 50 : 200);
  std::vector<double> a(views.size()), b(views.size());
  struct CountRays {
    bool any = false;
    void beginRay() { any = false; }
    double cell(std::size_t, float, bool counted) {
      const double first = counted && !any ? 1.0 : 0.0;
      any |= counted;
      return first;
    }
    double endRay(bool) { return 0.0; }
    double finishView(double s) { return s; }
  };
  caster.scoreBatch(map, views, a, 2, CountRays{});
  reference.scoreBatch(map, views, b, 1, CountRays{});
  EXPECT_EQ(a, b);
  // The culling pays: far fewer rays cast than the 3072 per view.
  EXPECT_LT(caster.stats().rays_cast, 3072u * views.size() / 3);
  EXPECT_EQ(caster.stats().views, views.size());
}
