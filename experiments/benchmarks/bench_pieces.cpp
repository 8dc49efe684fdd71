// Google Benchmark of the pieces of view evaluation (docs/performance.md):
//   build/bin/vantage_bench_pieces --benchmark_min_time=0.5
// Ratios are meaningful only within one run on one machine.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "vantage/capture.hpp"
#include "vantage/context.hpp"
#include "vantage/information.hpp"
#include "vantage/plugin_factory.hpp"
#include "vantage/registry.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/target_volume.hpp"
#include "vantage/view_ray_caster.hpp"
#include "vantage/world_model.hpp"

using namespace vantage;

namespace {
struct Fixture {
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  CameraModel camera = CameraModel::primesense();
  TargetVolume target{scene.target, 1.5, TargetVolume::Shape::Cube};
  View first{Eigen::Vector3d(0.5361, 0, 1.3067), kPi, deg2rad(30.5)};
  std::vector<Eigen::Vector3f> cloud;
  WorldModel map;
  std::vector<View> views;
  Fixture() {
    MapOptions o;
    o.max_range_m = 3.0;
    map = WorldModel(o);
    std::mt19937_64 rng(1);
    cloud =
        toWorld(sim::DepthCamera(scene, camera, {}, 1).capture(first.T_world_camera(), rng), first.T_world_camera());
    map.insertCloud(cloud, first.position_m, 1);
    for (int i = 0; i < 24; ++i)
      for (int k = 0; k < 40; ++k) {
        const double a = 2 * kPi * i / 24;
        View v(Eigen::Vector3d(0.5361 * std::cos(a), 0.5361 * std::sin(a), 1.3067), wrapAngle(a + kPi), deg2rad(30.5));
        v.position_m += 0.1 * Eigen::Vector3d(k % 7 - 3, (k / 7) % 3 - 1, k % 5 - 2);
        views.push_back(v);
      }
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}
// The kernel the thesis scorer ships.
GaussianKernel gaussian() { return GaussianKernel::make(0.5, 0.1, 1.0); }
}  // namespace

static void BM_GridSnapshot(benchmark::State& s) {
  Fixture& f = fixture();
  Box3d region = f.target.box();
  for (const auto& v : f.views) region.extend(v.position_m);
  for (auto _ : s) benchmark::DoNotOptimize(OccupancyGrid(f.map, region));
}
BENCHMARK(BM_GridSnapshot)->Unit(benchmark::kMillisecond);

static void BM_RayTraversal(benchmark::State& s) {
  Fixture& f = fixture();
  const OccupancyGrid grid(f.map, Box3d(Eigen::Vector3d(-1, -1, 0.3), Eigen::Vector3d(1, 1, 1.7)));
  std::int64_t steps = 0;
  for (auto _ : s) {
    double sum = 0;
    grid.traverse(Eigen::Vector3d(0.9, 0.37, 1.55), Eigen::Vector3d(-1.7, -0.61, -1.1), 0.0, 1.0,
                  [&](std::size_t, float p, double, double) {
                    sum += p;
                    ++steps;
                    return true;
                  });
    benchmark::DoNotOptimize(sum);
  }
  s.counters["ns_per_voxel"] =
      benchmark::Counter(double(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RayTraversal);

static void BM_OctoMapKeyRay(benchmark::State& s) {
  Fixture& f = fixture();
  octomap::KeyRay keys;
  std::int64_t lookups = 0;
  for (auto _ : s) {
    f.map.octree().computeRayKeys(octomap::point3d(0.9f, 0.37f, 1.55f), octomap::point3d(-0.8f, -0.24f, 0.45f), keys);
    double sum = 0;
    for (const auto& k : keys) {
      const auto* n = f.map.octree().search(k);
      sum += n ? n->getOccupancy() : 0.5;
      ++lookups;
    }
    benchmark::DoNotOptimize(sum);
  }
  s.counters["ns_per_voxel"] =
      benchmark::Counter(double(lookups), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OctoMapKeyRay);

static void BM_ScoreBatch(benchmark::State& s) {
  Fixture& f = fixture();
  ViewRayCaster caster;
  caster.configure(f.camera, 10, 0.8, f.target.box(),
                   s.range(0) ? ViewRayCaster::Engine::Fast : ViewRayCaster::Engine::Reference);
  std::vector<View> views(f.views.begin(), f.views.begin() + (s.range(0) ? 960 : 48));
  std::vector<double> scores(views.size());
  for (auto _ : s) caster.scoreBatch(f.map, views, scores, int(s.range(1)), gaussian());
  s.SetItemsProcessed(std::int64_t(s.iterations()) * std::int64_t(views.size()));  // views/s
}
BENCHMARK(BM_ScoreBatch)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"fast", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A shipped scorer against the same gain as a Python function (plugins/scorer/python, the numpy
// Gaussian of its test): 1,000 views, one thread each, scores equal to 1e-9 (the test).
static void BM_GaussianCxxVsPython(benchmark::State& s) {
  Fixture& f = fixture();
  static const PluginRegistry registry({VANTAGE_BUILD_PLUGIN_DIR});
  const bool python = s.range(0) == 1;
  if (python && !registry.tryFind(Role::Scorer, "python")) {
    s.SkipWithError("the python scorer is not built");
    return;
  }
  UavModel uav;
  const PlanningContext ctx(f.map, f.camera, f.target, Box3d(Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 3)), uav,
                            1, 1);
  PluginFactory factory(registry, ctx);
  const std::string yaml =
      python ? "{module: numpy_gaussian, path: '" VANTAGE_SOURCE_DIR "/tests/plugins/scorer/python'}" : "{}";
  auto scorer = factory.scorer(factory.config(Role::Scorer, python ? "python" : "gaussian", yaml));
  std::vector<View> views(f.views);
  views.insert(views.end(), f.views.begin(), f.views.begin() + 40);
  std::vector<double> scores(views.size());
  for (auto _ : s) scorer->scoreBatch(views, scores);
  s.SetItemsProcessed(std::int64_t(s.iterations()) * std::int64_t(views.size()));
}
BENCHMARK(BM_GaussianCxxVsPython)->Arg(0)->Arg(1)->ArgName("python")->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_MapUpdate(benchmark::State& s) {
  Fixture& f = fixture();
  for (auto _ : s) {
    WorldModel m(f.map.options());
    if (s.range(0) == 0)
      m.insertCloudReference(f.cloud, f.first.position_m);
    else
      m.insertCloud(f.cloud, f.first.position_m, int(s.range(0)));
    benchmark::DoNotOptimize(m.revision());
  }
}
BENCHMARK(BM_MapUpdate)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads_0_is_octomap")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
