// The fast traversal engine against the reference (OctoMap key rays, full range) on random maps
// and views, for every ray-casting scorer (every scorer declaring the shared `engine` parameter).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "test_support.hpp"
#include "vantage/capture.hpp"
#include "vantage/errors.hpp"
#include "vantage/information.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/sparse_occupancy_grid.hpp"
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

// One full-resolution capture of the thesis' validation scene from `from` carves free space
// towards its target at (0, 0, 1).
void carveFrom(WorldModel& map, const CameraModel& camera, const View& from) {
  const sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  std::mt19937_64 noise(1);
  map.insertCloud(
      toWorld(sim::DepthCamera(scene, camera, {}, 1).capture(from.T_world_camera(), noise), from.T_world_camera()),
      from.position_m, 2);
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

// A mission whose dense snapshot would pass the budget scores on the sparse one: the same scores
// for every scorer that reads only the cells its rays visit; a scorer with side data per dense
// cell says it cannot.
TEST_P(EngineEquality, SparseSnapshotScoresAsTheDenseOne) {
  const bool needs_dense = GetParam() == "proximity_count" || GetParam() == "area_factor" || GetParam() == "python";
  std::mt19937 rng(77);
  double worst = 0.0;
  int compared = 0;
  for (int m = 0; m < 2; ++m) {
    WorldModel map;
    randomMap(map, rng);
    test::ContextSpec spec;
    if (m % 2) spec.target = TargetVolume({{0.013, -0.007, 1.004}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
    const PlanningContext dense_ctx = spec.make(map);
    Budget small;
    small.memory_mb = 1;  // the views' dense snapshot takes ~12 MiB; the sparse one ~0.2
    const PlanningContext sparse_ctx(map, spec.camera, spec.target, spec.workspace, spec.uav, spec.seed, spec.threads,
                                     small);
    const std::string yaml = test::withRequired(Role::Scorer, GetParam(), "{}");
    auto dense = test::makeScorer(dense_ctx, GetParam(), yaml);
    auto sparse = test::makeScorer(sparse_ctx, GetParam(), yaml);
    const auto views = randomViews(rng, test::kSanitized ? 10 : 40);
    std::vector<double> a(views.size()), b(views.size());
    dense->scoreBatch(views, a);
    if (needs_dense) {
      try {
        sparse->scoreBatch(views, b);
        ADD_FAILURE() << GetParam() << " scored on a sparse snapshot it cannot read";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("dense map snapshot"), std::string::npos) << e.what();
      }
      return;
    }
    sparse->scoreBatch(views, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1e-9, std::max(std::abs(a[i]), std::abs(b[i]))));
      ++compared;
    }
  }
  std::cout << "[ measured ] " << GetParam() << ": sparse vs dense, largest relative difference " << worst << " over "
            << compared << " views\n";
  EXPECT_LT(worst, 1e-9);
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

  // Where the box straddles the camera's plane or its near or far depth, the rectangle bounds the
  // box clipped to [near, far]: cameras inside the box, beside it looking anywhere, and about
  // far_m away, where only the near part of the box is in range. Each view casts every ray of
  // the image whose slab test passes (counted here over all of them), and scores as the
  // reference; not the far ones: OctoMap's key ray stops a cell short of its end point, so there
  // the reference misses the last cell in range.
  const Eigen::Vector3d centre = ctx.target().box().center();
  const CameraModel& cam = ctx.camera();
  std::uniform_real_distribution<double> any(-kPi, kPi), tilt(-1.4, 1.4), near_box(-0.35, 0.35), off(-0.2, 0.2);
  std::vector<View> near, far;
  for (int i = 0; i < (test::kSanitized ? 60 : 240); ++i) {
    const int kind = i % 3;
    if (kind < 2) {
      const double x = near_box(rng), y = near_box(rng), z = near_box(rng), yaw = any(rng), pitch = tilt(rng);
      near.emplace_back(centre + (kind == 0 ? 0.4 : 1.0) * Eigen::Vector3d(x, y, z), yaw, pitch);
    } else {
      const double a = any(rng), dz = off(rng), yaw = 0.3 * off(rng), pitch = 0.3 * off(rng);
      far.emplace_back(centre + Eigen::Vector3d((cam.far_m - 0.05) * std::cos(a), (cam.far_m - 0.05) * std::sin(a), dz),
                       a + kPi + yaw, pitch);
    }
  }
  std::vector<double> c(near.size()), d(near.size());
  caster.scoreBatch(map, near, c, 2, CountRays{});
  reference.scoreBatch(map, near, d, 1, CountRays{});
  EXPECT_EQ(c, d);
  const std::vector<Eigen::Vector3d> rays = cam.subsampledRays();
  int partly = 0;  // views with some rays on the box, not all
  for (const auto* batch : {&near, &far})
    for (const View& v : *batch) {
      const Pose T = v.T_world_camera();
      std::uint64_t want = 0;
      for (const Eigen::Vector3d& r : rays) {
        double t0, t1;
        want += clipRayToBox(caster.targetBox(), T.translation(), T.linear() * r, cam.near_m, cam.far_m, t0, t1);
      }
      caster.resetStats();
      std::vector<double> one(1);
      caster.scoreBatch(map, {v}, one, 1, CountRays{});
      EXPECT_EQ(caster.stats().rays_cast, want) << "view at " << v.position_m.transpose();
      partly += want > 0 && want < rays.size();
    }
  EXPECT_GT(partly, int(near.size() + far.size()) / 3);
}

// The visibility gains leap through the free and the unknown space in front of the target
// (Clearance::Uniform) and give the scores of walking every cell, in far fewer steps.
TEST(ViewRayCaster, VisibilityGainsLeapThroughUniformSpaceWithTheWalksScores) {
  const CameraModel camera = CameraModel::primesense();
  MapOptions mo;
  mo.max_range_m = camera.far_m;
  WorldModel map(mo);
  const Eigen::Vector3d target(0, 0, 1.0);
  const auto look = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d to = target - p;
    return View(p, std::atan2(to.y(), to.x()), std::atan2(-to.z(), to.head<2>().norm()));
  };
  const View first = look({0.9, 0.0, 1.5});
  carveFrom(map, camera, first);
  // Views in the carved space and in the unknown space around it.
  std::vector<View> views;
  for (int i = 0; i < 24; ++i)
    for (const double radius : {0.7, 1.1, 1.5}) {
      const double a = 2 * kPi * i / 24;
      views.push_back(look({radius * std::cos(a), radius * std::sin(a), 1.2 + 0.1 * (i % 4)}));
    }
  const TargetVolume volume({target, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  for (const bool legacy : {false, true}) {
    const VisibilityKernel<VisibleEntropyGain> kernel{{}, legacy};
    ViewRayCaster walk, leap;
    walk.configure(camera, 10, 0.8, volume.box());
    leap.configure(camera, 10, 0.8, volume.box());
    walk.setClearance(Clearance::None);
    leap.setClearance(clearanceFor<decltype(kernel)>());
    ASSERT_EQ(leap.clearance(), Clearance::Uniform);
    std::vector<double> a(views.size()), b(views.size());
    walk.scoreBatch(map, views, a, 2, kernel);
    leap.scoreBatch(map, views, b, 2, kernel);
    double worst = 0.0;
    int scored = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
      worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1e-300, std::max(std::abs(a[i]), std::abs(b[i]))));
      scored += a[i] > 0.0;
    }
    const double steps = double(leap.stats().voxel_steps) / double(walk.stats().voxel_steps);
    std::cout << "[ measured ] visibility " << (legacy ? "legacy" : "paper") << ": largest relative difference "
              << worst << ", voxel steps leaping / walking " << steps << ", " << scored << " of " << views.size()
              << " views score above 0\n";
    EXPECT_LT(worst, 1e-12);  // pow against the product of equal factors
    EXPECT_LT(steps, 0.6);    // measured 0.50
    // Through unknown space the visibility halves per cell: most scores are tiny, few are zero.
    EXPECT_GT(scored, int(views.size()) / 2);
    EXPECT_EQ(walk.stats().rays_cast, leap.stats().rays_cast);
  }
}

// n additions in a row, made at once: the same double, bit for bit, across binades, in ties (where
// each sum's last bit decides), where x is below half the sum's last place, and where the sum or
// x rules the shortcut out.
TEST(ViewRayCaster, AddRepeatedIsTheSumOfAdditionsInARowBitForBit) {
  const auto inRow = [](double s, double x, std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) s += x;
    return s;
  };
  const auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30), count(0, 3000);
  int crossed = 0, ties = 0;
  for (int i = 0; i < 20000; ++i) {
    const double s = i % 17 == 0 ? 0.0 : std::ldexp(unit(rng), exponent(rng));
    double x = std::ldexp(unit(rng), exponent(rng));
    if (i % 7 == 0 && s > 0.0) {
      // x a whole number and a half of s's last place: every addition a tie.
      int e;
      std::frexp(s, &e);
      x = std::ldexp(1.0, e - 53) * (std::floor(unit(rng) * 1000.0) + 0.5);
      ++ties;
    }
    if (i % 11 == 0) x = -x;                   // ruled out: added one by one
    if (i % 13 == 0) x = s * 1e-17;            // below half a last place: no addition moves s
    if (i % 19 == 0) x = std::ldexp(1.0, 40);  // larger than s
    const std::uint64_t n = std::uint64_t(count(rng));
    const double expected = inRow(s, x, n), got = detail::addRepeated(s, x, n);
    ASSERT_EQ(bits(expected), bits(got)) << std::hexfloat << "s " << s << " x " << x << " n " << n << ": " << expected
                                         << " vs " << got;
    int e0, e1;
    std::frexp(s, &e0);
    std::frexp(expected, &e1);
    crossed += s > 0.0 && e1 > e0;
  }
  EXPECT_GT(crossed, 5000);  // the sums left their binade, often several times
  EXPECT_GT(ties, 2000);
  // A Gaussian sum's sizes: 4 (g(0.5)) added to a view's running total, thousands of times.
  for (const double s : {0.0, 3.989422804014327, 1000.0, 65535.9, 1e9})
    for (const std::uint64_t n : {1u, 2u, 300u, 100000u}) {
      const double x = 3.989422804014327, expected = inRow(s, x, n), got = detail::addRepeated(s, x, n);
      ASSERT_EQ(bits(expected), bits(got)) << s << " " << n;
    }
  EXPECT_TRUE(std::isnan(detail::addRepeated(1.0, std::nan(""), 3)));
  EXPECT_EQ(detail::addRepeated(1.0, 2.0, 0), 1.0);
}

namespace {
// The Gaussian without its leaps inside the target: it leaps in front of it only, then walks.
struct FrontOnlyGaussian : GaussianKernel {
  static constexpr bool kSumsRuns = false;
};
}  // namespace

// Inside a target whose cells are mostly unknown or free (a 3 m box at 5 cm after one capture),
// the Gaussian leaps through cells of one probability and adds g(p) once for each: the scores of
// walking every counted cell, bit for bit, in a fraction of the steps; also on the sparse
// snapshot (which walks) and where rays stop at the seen surface (occupied after two captures).
TEST(ViewRayCaster, TheGaussianLeapsThroughUniformSpaceInsideTheTargetWithTheWalksSums) {
  const double w = 3.0;
  sim::Scene scene;
  Pose at = Pose::Identity();
  at.translation() = Eigen::Vector3d(0, 0, -0.01);
  scene.add({"floor", sim::transformed(sim::makeBox({8, 8, 0.02}), at), false});
  at.translation() = Eigen::Vector3d(0, 0, w / 2);
  scene.add({"target", sim::transformed(sim::makeBox({w, w / 2, w}), at), true});
  CameraModel camera = CameraModel::primesense();
  camera.far_m = 8.0;
  MapOptions mo;
  mo.resolution_m = 0.05;
  mo.max_range_m = camera.far_m;
  const TargetVolume volume({at.translation(), std::hypot(w / 2, w / 4), w}, 1.5, TargetVolume::Shape::Cube);
  const auto look = [&](double a, double r, double z) {
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), z), to = at.translation() - p;
    return View(p, std::atan2(to.y(), to.x()), std::atan2(-to.z(), to.head<2>().norm()));
  };
  std::vector<View> views;
  for (int i = 0; i < 16; ++i)
    views.push_back(look(2 * kPi * i / 16 + 0.01, 4.1 + 0.05 * (i % 3), 1.8 + 0.07 * (i % 4)));
  for (const int captures : {1, 2}) {
    WorldModel map(mo);
    for (int c = 0; c < captures; ++c) {
      std::mt19937_64 noise(1);
      const View& from = views[std::size_t(c)];
      map.insertCloud(
          toWorld(sim::DepthCamera(scene, camera, {}, 1).capture(from.T_world_camera(), noise), from.T_world_camera()),
          from.position_m, 2);
    }
    const GaussianKernel kernel = GaussianKernel::make(0.5, 0.1, 1.0);
    ViewRayCaster runs, front, walk, sparse;
    for (ViewRayCaster* c : {&runs, &front, &walk, &sparse}) c->configure(camera, 10, 0.8, volume.box());
    walk.setClearance(Clearance::None);
    sparse.setDenseLimit(0);
    std::vector<double> a(views.size()), b(views.size()), c(views.size()), d(views.size());
    runs.scoreBatch(map, views, a, 2, kernel);
    front.scoreBatch(map, views, b, 2, FrontOnlyGaussian{kernel});
    ASSERT_EQ(front.clearance(), Clearance::Occupied);
    walk.scoreBatch(map, views, c, 2, kernel);
    sparse.scoreBatch(map, views, d, 2, kernel);
    ASSERT_EQ(runs.clearance(), Clearance::OccupiedAndUniform);
    ASSERT_FALSE(runs.sparse());
    ASSERT_TRUE(sparse.sparse());
    for (std::size_t i = 0; i < views.size(); ++i) {
      EXPECT_EQ(a[i], b[i]) << "view " << i << ", " << captures << " capture(s)";
      EXPECT_EQ(a[i], c[i]) << "view " << i;
      EXPECT_EQ(a[i], d[i]) << "view " << i;
      EXPECT_GT(a[i], 0.0) << "view " << i;
    }
    const double steps = double(runs.stats().voxel_steps) / double(front.stats().voxel_steps);
    std::cout << "[ measured ] " << captures << " capture(s): voxel steps leaping inside / walking inside " << steps
              << "\n";
    EXPECT_LT(steps, 0.5);  // measured 0.30 after one capture, 0.41 after two
    EXPECT_EQ(runs.stats().rays_cast, front.stats().rays_cast);
    // The sparse snapshot leaps over its blocks of one value, in front of the target and inside it.
    const double sparse_steps = double(sparse.stats().voxel_steps) / double(walk.stats().voxel_steps);
    std::cout << "[ measured ] sparse snapshot: voxel steps leaping / walking every cell " << sparse_steps << "\n";
    EXPECT_LT(sparse_steps, 0.5);  // measured 0.24 after one capture, 0.33 after two
  }
}

// A worker keeps each camera ray's direction terms while the orientation stays (an exhaustive
// grid's views share their seed's): the scores are those of computing every ray afresh, bit for
// bit, also when the orientations alternate and come back.
TEST(ViewRayCaster, AWorkersDirectionCacheScoresAsComputingEveryRayAfresh) {
  const CameraModel camera = CameraModel::primesense();
  MapOptions mo;
  mo.max_range_m = camera.far_m;
  WorldModel map(mo);
  const View first({0.9, 0.0, 1.5}, kPi, 0.5);
  carveFrom(map, camera, first);
  // Runs of one orientation on a lattice, then another, and the first again.
  std::vector<View> views;
  const double orientations[][2] = {{kPi, 0.5}, {kPi, 0.45}, {kPi - 0.2, 0.5}, {kPi, 0.5}};
  for (const auto& o : orientations)
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y)
        for (int z = 0; z < 3; ++z)
          views.emplace_back(Eigen::Vector3d(0.8 + 0.1 * x, 0.1 * y - 0.1, 1.4 + 0.1 * z), o[0], o[1]);
  const TargetVolume volume({Eigen::Vector3d(0, 0, 1.0), 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  const auto check = [&](const auto& kernel, const char* name) {
    ViewRayCaster caster;
    caster.configure(camera, 10, 0.8, volume.box());
    caster.setClearance(clearanceFor<std::decay_t<decltype(kernel)>>());
    for (const int threads : {1, 2}) {
      std::vector<double> batch(views.size());
      caster.scoreBatch(map, views, batch, threads, kernel);
      const OccupancyGrid& grid = caster.snapshot(map, views, threads);
      int scored = 0;
      for (std::size_t i = 0; i < views.size(); ++i) {
        EXPECT_EQ(batch[i], caster.scoreView(grid, views[i], kernel)) << name << ", view " << i;
        scored += batch[i] > 0.0;
      }
      EXPECT_GT(scored, int(views.size()) / 2) << name;
    }
  };
  check(GaussianKernel{}, "gaussian");
  check(VisibilityKernel<VisibleEntropyGain>{{}, false}, "visible entropy");

  // The cache itself: it forgets a ray when the orientation or the resolution changes.
  ViewRayCaster::DirectionCache cache;
  const Eigen::Vector3d ray(0.3, -0.2, 1.0);
  const Eigen::Matrix3d R1 = views.front().T_world_camera().linear(), R2 = views[27].T_world_camera().linear();
  cache.bind(R1, 0.025, 4);
  EXPECT_EQ(cache.get(2, ray).d.dir, R1 * ray);
  cache.bind(R2, 0.025, 4);
  EXPECT_EQ(cache.get(2, ray).d.dir, R2 * ray);
  cache.bind(R1, 0.025, 4);
  EXPECT_EQ(cache.get(2, ray).d.dir, R1 * ray);
  EXPECT_EQ(cache.get(2, ray).cells_per_t, (R1 * ray).norm() / 0.025);
  cache.bind(R1, 0.05, 4);
  EXPECT_EQ(cache.get(2, ray).cells_per_t, (R1 * ray).norm() / 0.05);
  EXPECT_EQ(cache.get(2, ray).d.t_delta[2], 0.05 / std::abs((R1 * ray).z()));
}

// The sparse snapshot holds the dense one's cells, in blocks only where the map knows something.
TEST(SparseOccupancyGrid, HoldsTheDenseCellsInBlocksWhereTheMapKnowsSomething) {
  std::mt19937 rng(5);
  WorldModel map;
  randomMap(map, rng);
  // Off the block grid on purpose: the region starts mid-block and ends mid-block.
  const Box3d region(Eigen::Vector3d(-0.61, -0.47, 0.33), Eigen::Vector3d(0.52, 0.58, 1.71));
  const OccupancyGrid dense(map, region);
  const SparseOccupancyGrid sparse(map, region);
  ASSERT_EQ(sparse.nx(), dense.nx());
  ASSERT_EQ(sparse.ny(), dense.ny());
  ASSERT_EQ(sparse.nz(), dense.nz());
  EXPECT_TRUE(sparse.origin() == dense.origin());
  std::size_t known = 0;
  for (int z = 0; z < dense.nz(); ++z)
    for (int y = 0; y < dense.ny(); ++y)
      for (int x = 0; x < dense.nx(); ++x) {
        ASSERT_EQ(sparse.at(x, y, z), dense.at(x, y, z)) << x << " " << y << " " << z;
        known += dense.at(x, y, z) != 0.5f;
      }
  // The random map's cells lie within 0.45 m of (0, 0, 1): 36 x 36 x 36 cells, at most
  // 6 x 6 x 6 blocks of 8^3 (5 x 5 x 5 whole ones, straddling one more per axis at most).
  EXPECT_GT(known, 2000u);
  EXPECT_LE(sparse.blocks(), 6u * 6u * 6u);
  EXPECT_LT(sparse.memoryMiB(), 0.5);
  // An empty map: no block, every cell unknown.
  const SparseOccupancyGrid empty(WorldModel(), region);
  EXPECT_EQ(empty.blocks(), 0u);
  EXPECT_EQ(empty.at(3, 4, 5), 0.5f);
}

// Where even the sparse snapshot passes the budget, scoring stops with the budget error.
TEST(ViewRayCaster, ASparseSnapshotOverTheBudgetIsRefused) {
  std::mt19937 rng(6);
  WorldModel map;
  randomMap(map, rng);
  const PlanningContext ctx = test::makeContext(map);
  ViewRayCaster caster;
  caster.configure(ctx.camera(), 10, 0.8, ctx.target().box());
  const auto views = randomViews(rng, 4);
  std::vector<double> out(views.size());
  caster.setMemoryBudget(1);  // dense ~12 MiB: sparse, ~0.2 MiB
  caster.scoreBatch(map, views, out, 1, GaussianKernel::make(0.5, 0.1, 1.0));
  EXPECT_TRUE(caster.sparse());
  EXPECT_GT(caster.sparseSnapshot().blocks(), 0u);
  ViewRayCaster tight;
  tight.configure(ctx.camera(), 10, 0.8, ctx.target().box());
  tight.setMemoryBudget(0.01);
  try {
    tight.scoreBatch(map, views, out, 1, GaussianKernel::make(0.5, 0.1, 1.0));
    ADD_FAILURE() << "a sparse snapshot over the budget was built";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sparse map snapshot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("budget.memory_mb"), std::string::npos) << e.what();
  }
  // Views kilometres out (a radius given in millimetres): the snapshot's bit per block of its box
  // alone would take terabytes, and the budget refuses it before anything is allocated.
  std::vector<View> far = views;
  far.push_back(View(Eigen::Vector3d(2e6, 2e6, 1.0), 0.0, 0.0));
  ViewRayCaster wide;
  wide.configure(ctx.camera(), 10, 0.8, ctx.target().box());
  std::vector<double> far_out(far.size());
  try {
    wide.scoreBatch(map, far, far_out, 1, GaussianKernel::make(0.5, 0.1, 1.0));
    ADD_FAILURE() << "a sparse snapshot over a box 2,000 km wide was built";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("budget.memory_mb"), std::string::npos) << e.what();
  }
  // A thin box: one view far out along y, 1.2 times as many blocks as the keys' 21 bits address.
  // Its bits pass the budget (about 2.5 M blocks by a few), so without its own check the keys of
  // blocks past 2^21 would alias nearer ones; it is refused with what it would span.
  const double long_m =
      1.2 * double(SparseOccupancyGrid::kMaxBlocksPerAxis) * SparseOccupancyGrid::kBlock * map.resolution();
  std::vector<View> thin = views;
  thin.push_back(View(Eigen::Vector3d(0.0, long_m, 1.0), 0.0, 0.0));
  ViewRayCaster line;
  line.configure(ctx.camera(), 10, 0.8, ctx.target().box());
  std::vector<double> thin_out(thin.size());
  try {
    line.scoreBatch(map, thin, thin_out, 1, GaussianKernel::make(0.5, 0.1, 1.0));
    ADD_FAILURE() << "a sparse snapshot " << long_m / 1000 << " km long was built";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("more than its block keys address (2097152 blocks"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SparseOccupancyGrid(map, Box3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, long_m, 0.1))),
               std::length_error);
  // Nor is it kept: after a map update that makes the held one stale and the new one too large,
  // scoring refuses every time rather than read the refused snapshot.
  caster.setMemoryBudget(0.01);
  map.setCell(Eigen::Vector3d(0.2, 0.1, 1.1), 0.9);
  map.finishEdits();
  EXPECT_THROW(caster.scoreBatch(map, views, out, 1, GaussianKernel::make(0.5, 0.1, 1.0)), ConfigError);
  EXPECT_THROW(caster.scoreBatch(map, views, out, 1, GaussianKernel::make(0.5, 0.1, 1.0)), ConfigError);
}
