#include "vantage/experiments/bench.hpp"

#include <octomap/OcTree.h>
#include <stdlib.h>
#include <sys/resource.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <tuple>

#include "vantage/capture.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/information.hpp"
#include "vantage/mission.hpp"
#include "vantage/parallel.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/target_volume.hpp"
#include "vantage/view_ray_caster.hpp"
#include "vantage/world_model.hpp"
#include "vdb_peer.hpp"

namespace vantage::experiments {

std::unique_ptr<VdbPeer> makeVdbPeer(const WorldModel& map) {
  // Loaded once and never unloaded: the peer's code must outlive every peer made.
  static const auto make = [] {
    boost::dll::fs::error_code ec;
    const auto path = boost::dll::this_line_location(ec).parent_path() / "vantage" / "vantage_vdb_peer.so";
    try {
      static boost::dll::shared_library lib(path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
      return &lib.get<VdbPeer*(const WorldModel&)>("vantage_make_vdb_peer");
    } catch (const std::exception& e) {
      throw Error("cannot load the OpenVDB peer '" + path.string() + "': " + e.what() +
                  " (it is built with vantage; rebuild, or reinstall)");
    }
  }();
  return std::unique_ptr<VdbPeer>(make(map));
}

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The thesis' circle (Eq. 4.1-4.2 for r 0.1, h 0.2, alpha 45, beta 10, tau 30.5): R, Z above base.
std::vector<View> initialViews() {
  const double tm = std::tan(deg2rad(30.5 - 12.5)), tp = std::tan(deg2rad(30.5 + 12.5));
  const double Z = tp * (2 * 0.1 * tm + 0.2) / (tp - tm), R = Z / tp + 0.1;
  std::vector<View> v;
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * kPi * i / 24;
    v.emplace_back(Eigen::Vector3d(R * std::cos(a), R * std::sin(a), 0.9 + Z), wrapAngle(a + kPi), deg2rad(30.5));
  }
  return v;
}

// The kernel the thesis scorer ships (plugins/scorer/gaussian): mu 0.5, sigma 0.1, k 1.
GaussianKernel gaussian() { return GaussianKernel::make(0.5, 0.1, 1.0); }

bool sameMap(const WorldModel& a, const WorldModel& b) {
  for (auto it = a.octree().begin_leafs(), end = a.octree().end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* n = b.octree().search(it.getCoordinate());
    if (!n || n->getLogOdds() != it->getLogOdds()) return false;
  }
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The largest relative difference between two score lists.
double maxRelDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double m = std::max(std::abs(a[i]), std::abs(b[i]));
    if (m > 0) worst = std::max(worst, std::abs(a[i] - b[i]) / m);
  }
  return worst;
}

// A cloud from `view` inserted into `map` (empty) and, OctoMap's way, into an empty map of the
// same options: the median of kMapUpdateRepeats updates each way (alternated, each into an empty
// map: one update is a tenth of a second, and one slow one on a shared machine moved the ratio
// from 2 to 3), and whether the two maps are the same leaf for leaf.
constexpr int kMapUpdateRepeats = 3;
struct MapUpdateTiming {
  std::size_t points = 0;
  double octomap_s = 0, vantage_s = 0;
  bool same = false;
};
MapUpdateTiming timeMapUpdate(WorldModel& map, const std::vector<Eigen::Vector3f>& cloud, const View& view,
                              int threads) {
  MapUpdateTiming m;
  m.points = cloud.size();
  std::vector<double> octomap_s, vantage_s;
  for (int k = 0; k < kMapUpdateRepeats; ++k) {
    WorldModel reference(map.options()), fast(map.options());
    auto t = Clock::now();
    reference.insertCloudReference(cloud, view.position_m);
    octomap_s.push_back(since(t));
    t = Clock::now();
    fast.insertCloud(cloud, view.position_m, threads);
    vantage_s.push_back(since(t));
    if (k + 1 == kMapUpdateRepeats) {
      m.same = sameMap(fast, reference) && sameMap(reference, fast);
      map = std::move(fast);
    }
  }
  m.octomap_s = median(octomap_s);
  m.vantage_s = median(vantage_s);
  return m;
}
}  // namespace

BenchEvalResult benchEval(const BenchEvalOptions& opt) {
  BenchEvalResult r;
  r.threads = opt.threads > 0 ? opt.threads : hardwareThreads();
  const sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  const CameraModel camera = CameraModel::primesense();  // 64 x 48 rays at ray_step_px 10
  const TargetVolume target(scene.target, 1.5, TargetVolume::Shape::Cube);
  const std::vector<View> initial = initialViews();

  // The map after the first main cloud (640 x 480, from the first initial view), inserted both ways.
  MapOptions mo;
  mo.max_range_m = camera.far_m;
  WorldModel map(mo);
  std::mt19937_64 rng(opt.seed);
  const auto cloud = toWorld(sim::DepthCamera(scene, camera, {}, 1).capture(initial[0].T_world_camera(), rng),
                             initial[0].T_world_camera());
  const MapUpdateTiming mu = timeMapUpdate(map, cloud, initial[0], r.threads);
  r.cloud_points = mu.points;
  r.map_update_octomap_s = mu.octomap_s;
  r.map_update_s = mu.vantage_s;
  r.map_update_same = mu.same;

  ViewRayCaster fast, reference;
  fast.configure(camera, 10, 0.8, target.box());
  reference.configure(camera, 10, 0.8, target.box(), ViewRayCaster::Engine::Reference);

  // (a) one view at a time: the 24 initial views, repeated.
  std::vector<double> s_fast(initial.size()), s_ref(initial.size());
  std::vector<View> one(1);
  std::vector<double> out(1);
  auto t = Clock::now();
  for (int k = 0; k < opt.single_view_repeats; ++k)
    for (const View& v : initial) {
      one[0] = v;
      fast.scoreBatch(map, one, out, 1, gaussian());
    }
  r.one_view_fast_s = since(t) / double(opt.single_view_repeats * initial.size());
  t = Clock::now();
  for (int k = 0; k < opt.single_view_repeats; ++k)
    for (const View& v : initial) {
      one[0] = v;
      reference.scoreBatch(map, one, out, 1, gaussian());
    }
  r.one_view_reference_s = since(t) / double(opt.single_view_repeats * initial.size());
  r.one_view_ratio = r.one_view_reference_s / r.one_view_fast_s;

  // (b) the validation set: 24 x n^3 views (offsets as in exhaustive_grid).
  std::vector<View> sweep;
  const int n = opt.grid_n, c = n / 2;
  for (const View& v0 : initial)
    for (int iz = 0; iz < n; ++iz)
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          View v = v0;
          v.position_m += 0.1 * Eigen::Vector3d(ix - c, iy - c, iz - c);
          sweep.push_back(v);
        }
  r.sweep_views = sweep.size();
  std::vector<double> sweep_scores(sweep.size());
  fast.resetStats();
  t = Clock::now();
  fast.scoreBatch(map, sweep, sweep_scores, r.threads, gaussian());
  r.sweep_s = since(t);
  const RayCastStats st = fast.stats();
  r.rays_per_s = double(st.rays_cast) / r.sweep_s;
  r.voxel_steps_per_s = double(st.voxel_steps) / r.sweep_s;

  // The reference on a fixed random subset of the sweep, same threads, scaled up.
  std::mt19937_64 pick(opt.seed + 1);
  std::vector<View> subset;
  std::vector<double> subset_fast;
  std::uniform_int_distribution<std::size_t> any(0, sweep.size() - 1);
  for (int i = 0; i < opt.reference_subset; ++i) {
    const std::size_t k = any(pick);
    subset.push_back(sweep[k]);
    subset_fast.push_back(sweep_scores[k]);
  }
  std::vector<double> subset_ref(subset.size());
  t = Clock::now();
  reference.scoreBatch(map, subset, subset_ref, r.threads, gaussian());
  r.reference_s_per_view = since(t) / double(subset.size());
  r.fast_s_per_view = r.sweep_s / double(sweep.size());
  r.reference_sweep_s = r.reference_s_per_view * double(sweep.size());
  r.ratio = r.reference_s_per_view / r.fast_s_per_view;
  r.max_rel_diff = maxRelDiff(subset_fast, subset_ref);

  // (d) The visibility-weighted gains walked every cell from the camera until they too could leap
  // (Clearance::Uniform): both timed with their snapshot, as a mission's first batch is.
  {
    const VisibilityKernel<VisibleEntropyGain> vis{{}, false};
    ViewRayCaster walk, leap;
    walk.configure(camera, 10, 0.8, target.box());
    leap.configure(camera, 10, 0.8, target.box());
    walk.setClearance(Clearance::None);
    leap.setClearance(clearanceFor<decltype(vis)>());
    std::vector<double> a(sweep.size()), b(sweep.size());
    t = Clock::now();
    walk.scoreBatch(map, sweep, a, r.threads, vis);
    r.visibility_walk_s = since(t);
    t = Clock::now();
    leap.scoreBatch(map, sweep, b, r.threads, vis);
    r.visibility_leap_s = since(t);
    r.visibility_ratio = r.visibility_walk_s / r.visibility_leap_s;
    r.visibility_max_rel_diff = maxRelDiff(a, b);
    r.visibility_walk_steps = double(walk.stats().voxel_steps);
    r.visibility_leap_steps = double(leap.stats().voxel_steps);
  }

  // OpenVDB's DDA on its own fixed subset (it is fast enough for more views than the reference).
  const auto vdb = makeVdbPeer(map);
  r.vdb_build_s = vdb->buildSeconds();
  r.vdb_mib = vdb->memoryMiB();
  std::vector<View> vdb_views;
  std::vector<double> vdb_fast;
  for (int i = 0; i < opt.vdb_subset; ++i) {
    const std::size_t k = any(pick);
    vdb_views.push_back(sweep[k]);
    vdb_fast.push_back(sweep_scores[k]);
  }
  std::vector<double> vdb_scores;
  t = Clock::now();
  vdb->scoreBatch(vdb_views, camera, 0.8, fast.targetBox(), gaussian(), vdb_scores, r.threads);
  r.vdb_views = vdb_views.size();
  r.vdb_s_per_view = since(t) / double(vdb_views.size());
  r.vdb_ratio = r.vdb_s_per_view / r.fast_s_per_view;
  r.vdb_max_rel_diff = maxRelDiff(vdb_fast, vdb_scores);
  return r;
}

namespace {
// The scale benchmark's scene: a w x w/2 x w box on a floor, and 24 views around it.
struct ScaleScene {
  sim::Scene scene;
  std::vector<View> views;
  CameraModel camera;
};

ScaleScene scaleScene(double w) {
  ScaleScene s;
  const double floor = std::max(4.0, 4 * w);
  Pose at = Pose::Identity();
  at.translation() = Eigen::Vector3d(0, 0, -0.01);
  s.scene.add({"floor", sim::transformed(sim::makeBox({floor, floor, 0.02}), at), false});
  at.translation() = Eigen::Vector3d(0, 0, w / 2);
  s.scene.add({"target", sim::transformed(sim::makeBox({w, w / 2, w}), at), true});
  s.scene.target.center_m = at.translation();
  s.scene.target.radius_m = std::hypot(w / 2, w / 4);
  s.scene.target.height_m = w;
  s.scene.name = "scale_box";
  const double R = w + 1.0, z = w / 2 + 0.3;
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * kPi * i / 24;
    s.views.emplace_back(Eigen::Vector3d(R * std::cos(a), R * std::sin(a), z), wrapAngle(a + kPi), std::atan2(0.3, R));
  }
  s.camera = CameraModel::primesense();
  s.camera.far_m = std::max(s.camera.far_m, R + w);
  return s;
}

ScalePoint scalePoint(const std::string& varies, double res, double w, int step, const BenchScaleOptions& opt,
                      int threads) {
  ScalePoint p;
  p.varies = varies;
  p.resolution_m = res;
  p.target_m = w;
  const ScaleScene s = scaleScene(w);
  p.rays_w = s.camera.width / step;
  p.rays_h = s.camera.height / step;
  const TargetVolume target(s.scene.target, 1.5, TargetVolume::Shape::Cube);
  MapOptions mo;
  mo.resolution_m = res;
  mo.max_range_m = s.camera.far_m;
  WorldModel map(mo);
  std::mt19937_64 rng(opt.seed);
  const View& first = s.views[0];
  const auto cloud = toWorld(sim::DepthCamera(s.scene, s.camera, {}, 1, threads).capture(first.T_world_camera(), rng),
                             first.T_world_camera());
  const MapUpdateTiming mu = timeMapUpdate(map, cloud, first, threads);
  p.cloud_points = mu.points;
  p.map_update_octomap_s = mu.octomap_s;
  p.map_update_s = mu.vantage_s;
  p.same_map = mu.same;
  p.octree_mib = double(map.octree().memoryUsage()) / (1 << 20);

  ViewRayCaster fast, reference;
  fast.configure(s.camera, step, 0.8, target.box());
  reference.configure(s.camera, step, 0.8, target.box(), ViewRayCaster::Engine::Reference);
  std::vector<double> scores(s.views.size());
  fast.scoreBatch(map, s.views, scores, threads, gaussian());  // builds the snapshot, not timed
  const OccupancyGrid& grid = fast.snapshot(map, s.views, threads);
  p.snapshot_cells = std::size_t(grid.nx()) * grid.ny() * grid.nz();
  p.snapshot_mib = double(p.snapshot_cells) * 2 * sizeof(float) / (1 << 20);
  fast.resetStats();
  auto t = Clock::now();
  fast.scoreBatch(map, s.views, scores, threads, gaussian());
  p.views = s.views.size();
  p.s_per_view = since(t) / double(p.views);
  const RayCastStats st = fast.stats();
  p.rays_per_view = double(st.rays_cast) / double(p.views);
  p.voxel_steps_per_view = double(st.voxel_steps) / double(p.views);
  // OctoMap's way on every (24 / reference_views)-th view, single batch on the same threads.
  std::vector<View> some;
  std::vector<double> fast_some;
  const std::size_t every = std::max<std::size_t>(1, s.views.size() / std::size_t(std::max(1, opt.reference_views)));
  for (std::size_t i = 0; i < s.views.size() && int(some.size()) < opt.reference_views; i += every)
    some.push_back(s.views[i]), fast_some.push_back(scores[i]);
  std::vector<double> ref(some.size());
  t = Clock::now();
  reference.scoreBatch(map, some, ref, threads, gaussian());
  p.reference_views = some.size();
  p.octomap_s_per_view = some.empty() ? 0 : since(t) / double(some.size());
  p.max_rel_diff = maxRelDiff(fast_some, ref);
  // The same engine on its sparse snapshot (what a scene past the dense limit gets).
  ViewRayCaster sparse;
  sparse.configure(s.camera, step, 0.8, target.box());
  sparse.setDenseLimit(0);
  std::vector<double> sparse_scores(s.views.size());
  sparse.scoreBatch(map, s.views, sparse_scores, threads, gaussian());  // builds the snapshot, not timed
  p.sparse_mib = sparse.sparseSnapshot().memoryMiB();
  t = Clock::now();
  sparse.scoreBatch(map, s.views, sparse_scores, threads, gaussian());
  p.sparse_s_per_view = since(t) / double(s.views.size());
  p.sparse_max_rel_diff = maxRelDiff(scores, sparse_scores);
  // OpenVDB's DDA on every view, on the same threads and rays.
  CameraModel rays = s.camera;
  rays.ray_step_px = step;
  const auto vdb = makeVdbPeer(map);
  p.vdb_mib = vdb->memoryMiB();
  p.vdb_build_s = vdb->buildSeconds();
  std::vector<double> vdb_scores;
  t = Clock::now();
  vdb->scoreBatch(s.views, rays, 0.8, fast.targetBox(), gaussian(), vdb_scores, threads);
  p.vdb_s_per_view = since(t) / double(s.views.size());
  p.vdb_max_rel_diff = maxRelDiff(scores, vdb_scores);
  return p;
}
}  // namespace

BenchScaleResult benchScale(const BenchScaleOptions& opt) {
  BenchScaleResult r;
  r.threads = opt.threads > 0 ? opt.threads : hardwareThreads();
  const double w0 = opt.targets_m.empty() ? 0.3 : opt.targets_m[0];
  const int step0 = opt.ray_steps.empty() ? 10 : opt.ray_steps[0];
  for (double res : opt.resolutions_m) r.points.push_back(scalePoint("resolution", res, w0, step0, opt, r.threads));
  for (double w : opt.targets_m) r.points.push_back(scalePoint("target", 0.05, w, step0, opt, r.threads));
  for (int step : opt.ray_steps) r.points.push_back(scalePoint("rays", 0.025, w0, step, opt, r.threads));
  struct rusage u {};
  ::getrusage(RUSAGE_SELF, &u);
  r.peak_rss_mib = double(u.ru_maxrss) / 1024.0;
  return r;
}

std::string toJson(const BenchScaleResult& r) {
  nlohmann::json points = nlohmann::json::array();
  for (const ScalePoint& p : r.points)
    points.push_back({{"varies", p.varies},
                      {"resolution_m", p.resolution_m},
                      {"target_m", p.target_m},
                      {"rays", {p.rays_w, p.rays_h}},
                      {"map_update",
                       {{"points", p.cloud_points},
                        {"vantage_s", p.map_update_s},
                        {"octomap_s", p.map_update_octomap_s},
                        {"ratio", p.map_update_octomap_s / p.map_update_s},
                        {"same_map", p.same_map}}},
                      {"view",
                       {{"views", p.views},
                        {"vantage_s", p.s_per_view},
                        {"octomap_views", p.reference_views},
                        {"octomap_s", p.octomap_s_per_view},
                        {"ratio", p.octomap_s_per_view / p.s_per_view},
                        {"rays", p.rays_per_view},
                        {"voxel_steps", p.voxel_steps_per_view},
                        {"ns_per_voxel_step", 1e9 * p.s_per_view / std::max(1.0, p.voxel_steps_per_view)},
                        {"max_rel_diff", p.max_rel_diff},
                        {"openvdb_s", p.vdb_s_per_view},
                        {"openvdb_ratio", p.vdb_s_per_view / p.s_per_view},
                        {"openvdb_max_rel_diff", p.vdb_max_rel_diff},
                        {"sparse_s", p.sparse_s_per_view},
                        {"sparse_ratio", p.sparse_s_per_view / p.s_per_view},
                        {"sparse_max_rel_diff", p.sparse_max_rel_diff}}},
                      {"memory_mib",
                       {{"snapshot", p.snapshot_mib},
                        {"sparse_snapshot", p.sparse_mib},
                        {"octree", p.octree_mib},
                        {"openvdb", p.vdb_mib}}},
                      {"openvdb_build_s", p.vdb_build_s},
                      {"snapshot_cells", p.snapshot_cells}});
  return nlohmann::json{{"threads", r.threads}, {"points", points}, {"peak_rss_mib", r.peak_rss_mib}}.dump(2);
}

std::string toText(const BenchScaleResult& r) {
  std::string out = "scale: a box target (w x w/2 x w) on a floor, 24 views on a circle of radius w + 1 m, " +
                    std::to_string(r.threads) +
                    " thread(s); OctoMap's way, OpenVDB's DDA and Vantage's sparse snapshot beside each point\n";
  out +=
      "  varies      res     target  rays       | map update: Vantage  OctoMap  ratio same | per view: Vantage   "
      "OctoMap   ratio  OpenVDB   ratio   sparse   ratio  voxel steps  ns/step | snapshot MiB  sparse MiB  octree MiB  "
      "OpenVDB MiB\n";
  char buf[512];
  for (const ScalePoint& p : r.points) {
    std::snprintf(buf, sizeof buf,
                  "  %-10s  %5.3f m %5.1f m  %3d x %-3d  | %9.3f s %7.3f s %5.1fx  %-4s | %9.3f ms %8.2f ms %6.0fx "
                  "%7.2f ms %5.1fx %6.2f ms %5.1fx %11.0f %8.1f | "
                  "%12.1f %11.1f %11.1f %12.1f\n",
                  p.varies.c_str(), p.resolution_m, p.target_m, p.rays_w, p.rays_h, p.map_update_s,
                  p.map_update_octomap_s, p.map_update_octomap_s / p.map_update_s, p.same_map ? "yes" : "NO",
                  1e3 * p.s_per_view, 1e3 * p.octomap_s_per_view, p.octomap_s_per_view / p.s_per_view,
                  1e3 * p.vdb_s_per_view, p.vdb_s_per_view / p.s_per_view, 1e3 * p.sparse_s_per_view,
                  p.sparse_s_per_view / p.s_per_view, p.voxel_steps_per_view,
                  1e9 * p.s_per_view / std::max(1.0, p.voxel_steps_per_view), p.snapshot_mib, p.sparse_mib,
                  p.octree_mib, p.vdb_mib);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "  process peak resident memory: %.0f MiB\n", r.peak_rss_mib);
  return out + buf;
}

std::string toJson(const BenchEvalResult& r) {
  nlohmann::json j{
      {"reference_s_per_view", r.reference_s_per_view},
      {"fast_s_per_view", r.fast_s_per_view},
      {"ratio", r.ratio},
      {"sweep_s", r.sweep_s},
      {"sweep_views", r.sweep_views},
      {"reference_sweep_s", r.reference_sweep_s},
      {"one_view",
       {{"reference_s", r.one_view_reference_s}, {"fast_s", r.one_view_fast_s}, {"ratio", r.one_view_ratio}}},
      {"threads", r.threads},
      {"rays_per_s", r.rays_per_s},
      {"voxel_steps_per_s", r.voxel_steps_per_s},
      {"max_rel_diff", r.max_rel_diff},
      {"openvdb",
       {{"views", r.vdb_views},
        {"s_per_view", r.vdb_s_per_view},
        {"ratio", r.vdb_ratio},
        {"max_rel_diff", r.vdb_max_rel_diff},
        {"build_s", r.vdb_build_s},
        {"grid_mib", r.vdb_mib}}},
      {"visibility",
       {{"walk_s", r.visibility_walk_s},
        {"leap_s", r.visibility_leap_s},
        {"ratio", r.visibility_ratio},
        {"max_rel_diff", r.visibility_max_rel_diff},
        {"walk_voxel_steps", r.visibility_walk_steps},
        {"leap_voxel_steps", r.visibility_leap_steps}}},
      {"map_update",
       {{"points", r.cloud_points},
        {"octomap_s", r.map_update_octomap_s},
        {"vantage_s", r.map_update_s},
        {"same_map", r.map_update_same}}}};
  return j.dump(2);
}

std::string toText(const BenchEvalResult& r) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "view evaluation, thesis_validation at 0.025 m after the first main cloud, 64 x 48 rays, %d thread(s)\n"
                "  (a) one view  : reference %.3f ms, fast %.3f ms -> %.1fx (single thread, the 24 initial views)\n"
                "  (b) sweep     : %zu views in %.2f s (fast); reference ~%.1f s (from a subset) -> %.1fx\n"
                "                  per view: reference %.3f ms, fast %.4f ms\n"
                "  throughput    : %.1f M rays/s, %.1f M voxel steps/s\n"
                "  largest score difference fast vs reference: %.2e (relative)\n"
                "  OpenVDB DDA   : %zu views, %.4f ms a view -> fast %.1fx; largest difference %.2e; grid %.1f MiB, "
                "built in %.3f s\n"
                "  (d) visibility: occlusion_aware's kernel on the sweep, walking every cell %.2f s, leaping %.2f s "
                "-> %.1fx; voxel steps %.0f M -> %.0f M; largest difference %.2e\n"
                "  map update    : %zu points, OctoMap insertPointCloud %.3f s, Vantage %.3f s (%.1fx), same map: %s\n",
                r.threads, 1e3 * r.one_view_reference_s, 1e3 * r.one_view_fast_s, r.one_view_ratio, r.sweep_views,
                r.sweep_s, r.reference_sweep_s, r.ratio, 1e3 * r.reference_s_per_view, 1e3 * r.fast_s_per_view,
                r.rays_per_s / 1e6, r.voxel_steps_per_s / 1e6, r.max_rel_diff, r.vdb_views, 1e3 * r.vdb_s_per_view,
                r.vdb_ratio, r.vdb_max_rel_diff, r.vdb_mib, r.vdb_build_s, r.visibility_walk_s, r.visibility_leap_s,
                r.visibility_ratio, r.visibility_walk_steps / 1e6, r.visibility_leap_steps / 1e6,
                r.visibility_max_rel_diff, r.cloud_points, r.map_update_octomap_s, r.map_update_s,
                r.map_update_octomap_s / r.map_update_s, r.map_update_same ? "yes" : "NO");
  return buf;
}

BenchMissionResult benchMission(const BenchMissionOptions& opt, const PluginRegistry& registry) {
  if (opt.repeats < 1) throw ConfigError("bench mission: --repeats must be at least 1");
  const MissionConfig cfg = loadConfig(opt.config, registry);
  BenchMissionResult r;
  r.config = opt.config;
  r.mission = cfg.name;
  r.seed = cfg.seed;
  r.repeats = opt.repeats;
  char tmpl[] = "/tmp/vantage-bench-mission.XXXXXX";
  if (!::mkdtemp(tmpl)) throw Error("bench mission: cannot create a scratch folder in /tmp");
  const std::string scratch = tmpl;
  std::map<std::string, std::vector<double>> stages;
  std::vector<std::string> order;
  std::optional<std::tuple<std::size_t, std::size_t, std::optional<double>, std::optional<double>>> first;
  try {
    for (int k = 0; k < opt.repeats; ++k) {
      RunOptions ro;
      ro.out_dir = scratch + "/run";
      ro.overwrite = true;
      const MissionSummary s = runMission(cfg, registry, ro);
      r.totals_s.push_back(s.wall_time_s);
      for (const auto& [stage, sec] : s.stage_seconds) {
        if (!stages.count(stage)) order.push_back(stage);
        stages[stage].push_back(sec);
      }
      const std::optional<double> fscore = s.views_5mm ? std::optional<double>(s.views_5mm->fscore) : std::nullopt;
      const auto figures = std::make_tuple(s.views_evaluated, s.unknown_cells_final, s.model_chamfer_m, fscore);
      if (!first) {
        first = figures;
        r.status = toString(s.status);
        r.chamfer_m = s.model_chamfer_m.value_or(-1);
        r.fscore_5mm = fscore.value_or(-1);
      } else if (figures != *first) {
        r.same_numbers = false;
      }
    }
  } catch (...) {
    std::filesystem::remove_all(scratch);
    throw;
  }
  std::filesystem::remove_all(scratch);
  for (const auto& stage : order) r.median_stage_s.emplace_back(stage, median(stages[stage]));
  r.median_total_s = median(r.totals_s);
  return r;
}

std::string toJson(const BenchMissionResult& r) {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [stage, sec] : r.median_stage_s) stages[stage] = sec;
  nlohmann::json j{{"config", r.config},
                   {"mission", r.mission},
                   {"seed", r.seed},
                   {"repeats", r.repeats},
                   {"totals_s", r.totals_s},
                   {"median_total_s", r.median_total_s},
                   {"median_stage_s", stages},
                   {"same_numbers", r.same_numbers},
                   {"status", r.status},
                   {"model_chamfer_m", r.chamfer_m},
                   {"views_fscore_5mm", r.fscore_5mm}};
  return j.dump(2);
}

std::string toText(const BenchMissionResult& r) {
  std::string out = "mission '" + r.mission + "' (" + r.config + ", seed " + std::to_string(r.seed) + "), " +
                    std::to_string(r.repeats) + " run(s) in this process\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "  median wall time : %.2f s (runs:", r.median_total_s);
  out += buf;
  for (double t : r.totals_s) std::snprintf(buf, sizeof buf, " %.2f", t), out += buf;
  out += ")\n  median per stage :\n";
  for (const auto& [stage, sec] : r.median_stage_s) {
    std::snprintf(buf, sizeof buf, "    %-12s %7.3f s  (%4.1f %%)\n", stage.c_str(), sec,
                  r.median_total_s > 0 ? 100.0 * sec / r.median_total_s : 0.0);
    out += buf;
  }
  std::snprintf(buf, sizeof buf,
                "  status %s, model chamfer %.2f mm, F-score at 5 mm %.3f, same numbers every run: %s\n",
                r.status.c_str(), 1e3 * r.chamfer_m, r.fscore_5mm, r.same_numbers ? "yes" : "NO");
  out += buf;
  return out;
}

}  // namespace vantage::experiments
