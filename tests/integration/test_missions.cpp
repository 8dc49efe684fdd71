// End-to-end missions through the mission loop, with asserted, measured outcomes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "vantage/capture_log.hpp"
#include "vantage/errors.hpp"
#include "vantage/mission.hpp"

using namespace vantage;
namespace fs = std::filesystem;

namespace {
MissionSummary run(const std::string& config, const std::string& dir, const std::vector<Override>& o = {}) {
  const MissionConfig cfg = loadConfig(test::sourcePath(config), test::registry(), o);
  RunOptions opt;
  opt.out_dir = dir;
  return runMission(cfg, test::registry(), opt);
}

std::size_t lines(const std::string& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}
}  // namespace

// configs/thesis.yaml: measured on this scene (seed 1): 1728 -> 739 unknown cells with the first
// view and 322 after 5 (81 % observed; 114 of the 322 lie among the 192 cells wholly inside the
// cylinder, which only the GPS-like pose error lets a ray reach), and 100 % of the object's
// surface within one voxel of a captured point. Thresholds sit just below.
TEST(Missions, ThesisConfigModelsTheObject) {
  const std::string dir = test::tempDir("thesis");
  const MissionSummary s = run("configs/thesis.yaml", dir);
  EXPECT_EQ(s.status, MissionStatus::Success);
  EXPECT_EQ(s.termination, Termination::MaxViews);
  EXPECT_EQ(s.unknown_cells_initial, 1728u);
  EXPECT_LT(s.unknown_cells_final, 0.22 * s.unknown_cells_initial);
  ASSERT_GE(s.iterations.size(), 2u);
  EXPECT_LT(s.iterations[0].unknown_after, 0.45 * s.iterations[0].unknown_before) << "most cells in the first view";
  for (const auto& it : s.iterations) EXPECT_LE(it.unknown_after, it.unknown_before);
  ASSERT_TRUE(s.lenient_coverage);
  EXPECT_GT(*s.lenient_coverage, 0.95);
  ASSERT_TRUE(s.views_5mm && s.views_10mm);
  // The strict figures (main clouds only, 5 mm), measured at seed 1: recall 0.561 after the first
  // view and 0.831 after five, precision 1.000, F-score 0.907; the lenient figure is 0.687 and 1.0.
  EXPECT_GT(s.views_5mm->recall, 0.78);
  EXPECT_LT(s.views_5mm->recall, 0.9) << "the strict recall does not saturate";
  EXPECT_GT(s.views_5mm->precision, 0.99);
  EXPECT_LT(s.iterations[0].views_5mm->recall, *s.iterations[0].lenient_coverage);
  EXPECT_LE(s.views_5mm->recall, s.views_10mm->recall);
  EXPECT_LE(s.views_5mm->precision, s.views_10mm->precision);
  ASSERT_EQ(s.iterations.back().views_5mm->fscore, s.views_5mm->fscore);
  for (std::size_t i = 1; i < s.iterations.size(); ++i)
    EXPECT_GE(s.iterations[i].views_5mm->recall, s.iterations[i - 1].views_5mm->recall) << "recall never falls";
  // The cells wholly inside the solid cylinder (a 48-gon, r 0.1, z 0.9..1.1), no surface within a
  // cell's half-diagonal h of its centre, on the map's 2.5 cm grid of the 0.3 m target box: the
  // polygon's inside lies between the circles through its edge midpoints (r cos(pi / 48)) and its
  // corners (r), so their number lies between the counts of centres more than h inside those two
  // circles. Which of them stay unknown is measured, not assumed (pose and depth noise let rays in).
  const double h = 0.5 * std::sqrt(3.0) * 0.025;
  int lo = 0, hi = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k) {
        const double x = -0.1375 + 0.025 * i, y = -0.1375 + 0.025 * j, z = 0.8625 + 0.025 * k;
        const bool in_height = std::abs(z - 1.0) < 0.1 - h;
        lo += in_height && std::hypot(x, y) < 0.1 * std::cos(M_PI / 48) - h;
        hi += in_height && std::hypot(x, y) < 0.1 - h;
      }
  EXPECT_GT(lo, 150);  // about pi (r - h)^2 (0.2 - 2 h) / res^3
  ASSERT_TRUE(s.object_interior_cells && s.unknown_inside_object_final);
  EXPECT_GE(int(*s.object_interior_cells), lo);
  EXPECT_LE(int(*s.object_interior_cells), hi);
  std::size_t before = *s.object_interior_cells;
  for (const auto& it : s.iterations) {
    ASSERT_TRUE(it.unknown_inside_object);
    EXPECT_LE(*it.unknown_inside_object, it.unknown_after);
    EXPECT_LE(*it.unknown_inside_object, before) << "an observed cell stays observed";
    before = *it.unknown_inside_object;
  }
  EXPECT_EQ(*s.unknown_inside_object_final, *s.iterations.back().unknown_inside_object);
  ASSERT_TRUE(s.prior_error_m && s.refined_error_m && s.refined_error_deg && s.model_5mm);
  EXPECT_EQ(s.main_clouds, 5u);
  EXPECT_GT(s.help_clouds, 0u);
  ASSERT_TRUE(s.model_chamfer_m);
  EXPECT_GT(*s.model_chamfer_m, 0.0);
  // The joint registration under the config's GPS-like positioning, measured at seed 1: Chamfer
  // 4.3 mm (the sequential one: 17.5 mm), camera errors 50.1 -> 8.4 mm, the points' 53.3 -> 14.2 mm
  // (their 0.8 deg of rotation error left, 14 mm at a metre).
  EXPECT_LT(*s.model_chamfer_m, 0.008);
  EXPECT_LT(*s.refined_error_m, 0.3 * *s.prior_error_m);
  ASSERT_TRUE(s.prior_point_error_m && s.refined_point_error_m);
  EXPECT_LT(*s.refined_point_error_m, 0.4 * *s.prior_point_error_m);
  EXPECT_GT(*s.refined_point_error_m, *s.refined_error_m) << "the rotation error left moves the points further";
  for (const char* f : {"config.resolved.yaml", "summary.json", "iterations.csv", "views.csv", "log.txt",
                        "map_final.bt", "model.ply", "clouds/000_help.pcd", "clouds/poses.csv"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(lines(dir + "/iterations.csv"), 1 + s.iterations.size());
  // views.csv lists every evaluated view: the initial ones and the optimizer's (rejected too).
  EXPECT_GE(lines(dir + "/views.csv"), 1 + s.views_evaluated);
  std::ifstream js(dir + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["unknown_cells_initial"], 1728);
  EXPECT_DOUBLE_EQ(j["pose_error"]["refined_points_m"].get<double>(), *s.refined_point_error_m);
  EXPECT_DOUBLE_EQ(j["registration"][0]["prior_point_error_m"].get<double>(),
                   s.registrations.at(0).prior_point_error_m.value());
  EXPECT_TRUE(j["wall_time_s"].contains("score"));
  EXPECT_TRUE(j["ground_truth"]["available"].get<bool>());
  EXPECT_TRUE(j["model"].contains("chamfer_m"));
  EXPECT_EQ(j["registration"].size(), s.main_clouds + s.help_clouds);
  // Nothing half-written is left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Missions, SameConfigAndSeedSameNumbers) {
  const std::vector<Override> shorter = {{"termination.max_views", "2"}, {"output.save_clouds", "false"}};
  const MissionSummary a = run("configs/thesis.yaml", test::tempDir("det_a"), shorter);
  const MissionSummary b = run("configs/thesis.yaml", test::tempDir("det_b"), shorter);
  ASSERT_EQ(a.iterations.size(), b.iterations.size());
  for (std::size_t i = 0; i < a.iterations.size(); ++i) {
    EXPECT_EQ(a.iterations[i].max_score, b.iterations[i].max_score);
    EXPECT_EQ(a.iterations[i].unknown_after, b.iterations[i].unknown_after);
    EXPECT_TRUE(a.iterations[i].chosen.position_m == b.iterations[i].chosen.position_m);
  }
  EXPECT_EQ(a.lenient_coverage, b.lenient_coverage);
  EXPECT_EQ(a.views_5mm->fscore, b.views_5mm->fscore);
  EXPECT_EQ(a.model_chamfer_m, b.model_chamfer_m);
  auto other = shorter;
  other.push_back({"seed", "2"});
  const MissionSummary c = run("configs/thesis.yaml", test::tempDir("det_c"), other);
  EXPECT_NE(a.model_chamfer_m, c.model_chamfer_m) << "the seed drives the positioning noise";
}

// A scene whose dense snapshot would pass the budget is scored on the sparse one: the same
// mission, view for view. (fcl: octomap_clearance's own dense field would not fit 2 MiB.)
TEST(Missions, TheSparseSnapshotFliesTheSameMission) {
  const std::vector<Override> base = {{"termination.max_views", "2"},
                                      {"output.save_clouds", "false"},
                                      {"collision_checker", "fcl"},
                                      {"modeler.method", "none"}};
  auto sparse = base;
  sparse.push_back({"budget.memory_mb", "2"});  // the dense snapshot takes 3 MiB
  const std::string dense_dir = test::tempDir("sparse_dense"), sparse_dir = test::tempDir("sparse_sparse");
  const MissionSummary a = run("configs/thesis.yaml", dense_dir, base);
  const MissionSummary b = run("configs/thesis.yaml", sparse_dir, sparse);
  auto logged = [](const std::string& dir) { return test::readFile(dir + "/log.txt"); };
  EXPECT_EQ(logged(dense_dir).find("scorer snapshot: sparse"), std::string::npos);
  EXPECT_NE(logged(sparse_dir).find("scorer snapshot: sparse"), std::string::npos);
  ASSERT_EQ(a.status, MissionStatus::Success) << a.reason;
  ASSERT_EQ(b.status, MissionStatus::Success) << b.reason;
  ASSERT_EQ(a.iterations.size(), 2u);
  ASSERT_EQ(b.iterations.size(), 2u);
  for (std::size_t i = 0; i < a.iterations.size(); ++i) {
    EXPECT_EQ(a.iterations[i].max_score, b.iterations[i].max_score) << i;
    EXPECT_EQ(a.iterations[i].views_evaluated, b.iterations[i].views_evaluated) << i;
    EXPECT_EQ(a.iterations[i].unknown_after, b.iterations[i].unknown_after) << i;
    EXPECT_TRUE(a.iterations[i].chosen.position_m == b.iterations[i].chosen.position_m) << i;
  }
}

// map.help_clouds: the help clouds enter the map too (a one-factor experiment of
// docs/reproduction.md). The first flight is the same either way (the map only changes once it
// has flown), and the help clouds it took see more of the target than the main cloud alone.
// Measured (thesis.yaml, seed 1): 739 -> 536 unknown cells after the first view (its one help
// cloud), 527 -> 51 after the second (13 more).
TEST(Missions, HelpCloudsEnterTheMapOnlyWhenAsked) {
  const std::vector<Override> base = {
      {"termination.max_views", "2"}, {"output.save_clouds", "false"}, {"modeler.method", "none"}};
  auto with = base, without = base;
  with.push_back({"map.help_clouds", "true"});
  without.push_back({"map.help_clouds", "false"});
  const MissionSummary a = run("configs/thesis.yaml", test::tempDir("help_default"), base);
  const MissionSummary b = run("configs/thesis.yaml", test::tempDir("help_off"), without);
  const MissionSummary c = run("configs/thesis.yaml", test::tempDir("help_on"), with);
  ASSERT_EQ(a.status, MissionStatus::Success) << a.reason;
  ASSERT_EQ(c.status, MissionStatus::Success) << c.reason;
  ASSERT_EQ(a.iterations.size(), 2u);
  ASSERT_EQ(c.iterations.size(), 2u);
  // Off is the default, to the cell.
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(a.iterations[i].unknown_after, b.iterations[i].unknown_after) << i;
  // The same first flight, with help clouds on its way.
  EXPECT_EQ(a.iterations[0].unknown_before, c.iterations[0].unknown_before);
  EXPECT_TRUE(a.iterations[0].chosen.position_m == c.iterations[0].chosen.position_m);
  ASSERT_EQ(a.iterations[0].help_clouds, c.iterations[0].help_clouds);
  ASSERT_GT(c.iterations[0].help_clouds, 0);
  // Their cells are in the map only when asked.
  EXPECT_LT(c.iterations[0].unknown_after, a.iterations[0].unknown_after - 100);
}

// Every config shipped in configs/ (the ablations included) runs to completion with a model; two
// views keep it short.
TEST(Missions, EveryShippedConfigCompletesWithAModel) {
  std::vector<std::string> configs;
  for (const auto& e : fs::recursive_directory_iterator(test::sourcePath("configs")))
    // Mission configs; sweep files (sweeps/, experiments/) and scene files (scenes/) are not missions.
    if (e.path().extension() == ".yaml" && e.path().string().find("/sweeps/") == std::string::npos &&
        e.path().string().find("/experiments/") == std::string::npos &&
        e.path().string().find("/scenes/") == std::string::npos &&
        e.path().filename() != "ros_sim.yaml")  // flies through ROS: tests/plugins/executor/ros
      configs.push_back(fs::relative(e.path(), test::sourcePath("")).string());
  std::sort(configs.begin(), configs.end());
  ASSERT_GE(configs.size(), 28u);
  for (const auto& c : configs) {
    SCOPED_TRACE(c);
    const std::string dir = test::tempDir("config_" + fs::path(c).stem().string());
    const MissionSummary s =
        run(c, dir, {{"termination.max_views", "2"}, {"output.save_clouds", "false"}, {"output.save_views", "false"}});
    EXPECT_EQ(s.status, MissionStatus::Success) << s.reason;
    EXPECT_GE(s.main_clouds, 1u);
    EXPECT_LT(s.unknown_cells_final, s.unknown_cells_initial);
    EXPECT_TRUE(fs::exists(dir + "/model.ply"));
    EXPECT_GT(s.lenient_coverage.value_or(0), 0.3);
  }
}

TEST(Missions, AFailingPluginIsRecordedAndRethrown) {
  const std::string dir = test::tempDir("fail");
  // A scene mesh that does not exist: the run fails with the file named, and says so on disk.
  EXPECT_THROW(run("configs/thesis.yaml", dir, {{"scene.object_mesh", "no/such/mesh.ply"}}), IoError);
  std::ifstream js(dir + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["reason"].get<std::string>().find("no/such/mesh.ply"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/config.resolved.yaml"));
  EXPECT_FALSE(fs::exists(dir + "/model.ply"));
}

TEST(Missions, ExhaustiveGridRunsOnline) {
  const std::string dir = test::tempDir("grid");
  // A reduced validation set (24 x 6^3 views) for one step: the exhaustive optimum is at least as
  // good as hill climbing's on the same map.
  const MissionSummary g = run("configs/thesis.yaml", dir,
                               {{"termination.max_views", "1"},
                                {"optimizer", "exhaustive_grid"},
                                {"optimizer.n", "6"},
                                {"output.save_clouds", "false"}});
  const MissionSummary h = run("configs/thesis.yaml", test::tempDir("hill"),
                               {{"termination.max_views", "1"}, {"output.save_clouds", "false"}});
  ASSERT_EQ(g.iterations.size(), 1u);
  EXPECT_EQ(g.iterations[0].views_evaluated, 24u + 24u * 216u - 0u) << "initial + grid views, none rejected";
  // The grid contains hill climbing's lattice within +-0.3 m: it is at least as good, and here
  // both find the same view (measured: 112844.8 with 24 + 24 * 6^3 views against 43).
  EXPECT_GE(g.iterations[0].max_score, h.iterations[0].max_score - 1e-9);
  EXPECT_LT(h.iterations[0].views_evaluated * 50, g.iterations[0].views_evaluated);
}

namespace {
// The scalar numbers of a summary.json, everything but timings and the build.
std::map<std::string, std::string> numbers(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  std::map<std::string, std::string> out;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& v,
                                                                            const std::string& k) {
    if (v.is_object()) {
      for (const auto& [key, x] : v.items())
        if (key != "wall_time_s" && key.rfind("t_", 0) != 0) walk(x, k + "." + key);
    } else if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) walk(v[i], k + "[" + std::to_string(i) + "]");
    } else {
      out[k] = v.dump();
    }
  };
  walk(j, "");
  return out;
}
}  // namespace

// OMPL draws from one process-wide generator: each plan is seeded from the mission's seed, so two
// missions in one process give the numbers of two processes.
TEST(Missions, TwoOmplMissionsInOneProcessAreIdentical) {
  const std::vector<Override> o = {{"path_planner", "{type: ompl, planner: rrt, stop_at_first_solution: true}"},
                                   {"termination.max_views", "3"},
                                   {"output.save_clouds", "false"},
                                   {"modeler.method", "none"}};
  const std::string a = test::tempDir("ompl_a"), b = test::tempDir("ompl_b");
  run("configs/thesis.yaml", a, o);
  run("configs/thesis.yaml", b, o);
  EXPECT_EQ(numbers(a), numbers(b));
  std::ifstream ia(a + "/iterations.csv"), ib(b + "/iterations.csv");
  std::string la, lb;
  double path = 0;
  while (std::getline(ia, la) && std::getline(ib, lb)) {
    // Compare all but the timings at the end of each row.
    EXPECT_EQ(la.substr(0, la.find(",\"flown\"")), lb.substr(0, lb.find(",\"flown\"")));
  }
  const MissionSummary s = run("configs/thesis.yaml", test::tempDir("ompl_c"), o);
  for (const auto& it : s.iterations) path += it.path_length_m;
  EXPECT_GT(path, 0.0) << "the OMPL planner flew";
}

// A mission without a simulated scene: the replay executor brings a recorded run's captures.
// The map is built from the same clouds at the same estimated poses, so it has exactly the
// recorded run's unknown cells; there is no ground truth, and the summary says so.
TEST(Missions, ReplayRunsWithoutAScene) {
  const std::string recorded = test::tempDir("replay_recorded");
  const MissionSummary rec =
      run("configs/thesis.yaml", recorded, {{"termination.max_views", "3"}, {"modeler.method", "none"}});
  ASSERT_EQ(rec.status, MissionStatus::Success);
  const std::string dir = test::tempDir("replay_run");
  const MissionSummary s = run("configs/thesis.yaml", dir,
                               {{"scene", "{name: none}"},
                                {"workspace", "{min: [-3, -3, 0.1], max: [3, 3, 3]}"},
                                {"target", "{center: [0, 0, 1.0], radius_m: 0.1, height_m: 0.2}"},
                                {"executor", "{type: replay, run: " + recorded + "}"},
                                {"termination.max_views", "3"},
                                {"modeler.method", "none"}});
  EXPECT_EQ(s.status, MissionStatus::Success) << s.reason;
  ASSERT_EQ(s.iterations.size(), rec.iterations.size());
  for (std::size_t i = 0; i < s.iterations.size(); ++i) {
    EXPECT_EQ(s.iterations[i].unknown_before, rec.iterations[i].unknown_before) << i;
    EXPECT_EQ(s.iterations[i].unknown_after, rec.iterations[i].unknown_after) << i;
  }
  EXPECT_EQ(s.main_clouds, rec.main_clouds);
  EXPECT_EQ(s.help_clouds, rec.help_clouds);
  EXPECT_FALSE(s.lenient_coverage);
  EXPECT_FALSE(s.views_5mm);
  EXPECT_FALSE(s.model_chamfer_m);
  // The recording carried the true poses: the registration errors are still measured.
  ASSERT_EQ(s.registrations.size(), rec.registrations.size());
  ASSERT_TRUE(s.registrations[0].prior_error_m);
  EXPECT_NEAR(*s.registrations[3].prior_error_m, *rec.registrations[3].prior_error_m, 1e-9);
  std::ifstream js(dir + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_FALSE(j["ground_truth"]["available"].get<bool>());
  EXPECT_NE(j["ground_truth"]["why"].get<std::string>().find("no scene"), std::string::npos);
  EXPECT_FALSE(j.contains("lenient_coverage"));
  EXPECT_FALSE(j.contains("views"));
  EXPECT_FALSE(j.contains("model"));
  EXPECT_TRUE(fs::exists(dir + "/model.ply"));
}

// Same config and seed, same summary.json: at 1 and at 2 threads, and in two processes.
TEST(Missions, SameNumbersAtAnyThreadCountAndInTwoProcesses) {
  const std::vector<Override> o = {{"termination.max_views", "2"}, {"output.save_clouds", "false"}};
  auto with = [&](int threads) {
    auto v = o;
    v.push_back({"threads", std::to_string(threads)});
    return v;
  };
  const std::string one = test::tempDir("det_threads_1"), two = test::tempDir("det_threads_2");
  run("configs/thesis.yaml", one, with(1));
  run("configs/thesis.yaml", two, with(2));
  auto without_threads = [](std::map<std::string, std::string> n) {
    n.erase(".threads");
    return n;
  };
  EXPECT_EQ(without_threads(numbers(one)), without_threads(numbers(two)));
  // A second process: the CLI, same config and seed.
  const std::string proc = test::tempDir("det_process");
  const std::string cmd = std::string(VANTAGE_CLI) + " --log-level off run " + test::sourcePath("configs/thesis.yaml") +
                          " --out " + proc + " --set termination.max_views=2 --set output.save_clouds=false" +
                          " --set threads=2 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(numbers(two), numbers(proc));
}

// Runs that differ only in their modeller share one flight (a modeller ablation flies once), and
// each folder holds the run a mission of its own writes: the same numbers, the same model file.
TEST(Missions, RunsThatDifferOnlyInTheModellerShareOneFlightWithTheSameNumbers) {
  const std::vector<Override> flight = {
      {"termination.max_views", "2"}, {"output.save_clouds", "false"}, {"modeler.use_help_clouds", "false"}};
  const std::vector<std::vector<Override>> modellers = {
      {}, {{"modeler.method", "none"}, {"modeler.mesh", "none"}}, {{"modeler.registration", "sequential"}}};
  std::vector<MissionConfig> configs;
  std::vector<std::string> alone, shared;
  for (std::size_t k = 0; k < modellers.size(); ++k) {
    auto o = flight;
    o.insert(o.end(), modellers[k].begin(), modellers[k].end());
    configs.push_back(loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry(), o));
    alone.push_back(test::tempDir("variant_alone_" + std::to_string(k)));
    shared.push_back(test::tempDir("variant_shared_" + std::to_string(k)));
    RunOptions opt;
    opt.out_dir = alone.back();
    runMission(configs.back(), test::registry(), opt);
  }
  const std::vector<MissionSummary> s = runMissions(configs, shared, test::registry(), RunOptions{});
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(numbers(alone[k]), numbers(shared[k])) << "run " << k;
    EXPECT_EQ(test::readFile(alone[k] + "/model.ply"), test::readFile(shared[k] + "/model.ply")) << "run " << k;
    EXPECT_EQ(test::readFile(alone[k] + "/config.resolved.yaml"), test::readFile(shared[k] + "/config.resolved.yaml"))
        << "run " << k;
    ASSERT_TRUE(s[k].model_chamfer_m && s[k].refined_error_m && s[k].prior_error_m);
  }
  // Three different models of one flight: method none keeps every prior, and only the first
  // builds a mesh.
  EXPECT_EQ(*s[1].refined_error_m, *s[1].prior_error_m);
  EXPECT_NE(*s[0].refined_error_m, *s[0].prior_error_m);
  EXPECT_NE(*s[0].model_chamfer_m, *s[2].model_chamfer_m);
  EXPECT_TRUE(fs::exists(shared[0] + "/model_mesh.ply"));
  EXPECT_FALSE(fs::exists(shared[1] + "/model_mesh.ply"));
  // Each folder's log is its own run's: the flight's lines, then only its own modeller's.
  const std::string log0 = test::readFile(shared[0] + "/log.txt"), log1 = test::readFile(shared[1] + "/log.txt");
  EXPECT_NE(log0.find("view 1:"), std::string::npos);
  EXPECT_NE(log1.find("view 1:"), std::string::npos);
  EXPECT_NE(log0.find("pose_icp: marching cubes"), std::string::npos);
  EXPECT_EQ(log1.find("pose_icp: marching cubes"), std::string::npos) << "run 1 builds no mesh";
}

// With the map and the clouds saved, the flight's files are written once: the other runs' folders
// hold hard links to them, the same bytes as the run alone writes, and a replay reads them.
TEST(Missions, RunsThatShareAFlightLinkTheFlightsMapAndClouds) {
  const std::vector<Override> flight = {{"termination.max_views", "1"},
                                        {"output.save_clouds", "true"},
                                        {"output.save_map", "true"},
                                        {"modeler.use_help_clouds", "false"},
                                        {"modeler.mesh", "none"}};
  auto none = flight;
  none.push_back({"modeler.method", "none"});
  const std::vector<MissionConfig> configs = {
      loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry(), flight),
      loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry(), none)};
  const std::string a = test::tempDir("linked_a"), b = test::tempDir("linked_b"), alone = test::tempDir("linked_alone");
  runMissions(configs, {a, b}, test::registry(), RunOptions{});
  RunOptions opt;
  opt.out_dir = alone;
  runMission(configs[1], test::registry(), opt);
  std::vector<std::string> files = {"map_final.bt"};
  for (const auto& f : fs::directory_iterator(a + "/clouds")) files.push_back("clouds/" + f.path().filename().string());
  ASSERT_GE(files.size(), 4u) << "the map, the capture log and the clouds";
  std::size_t files_b = 0;
  for (const auto& f : fs::directory_iterator(b + "/clouds")) files_b += f.is_regular_file();
  EXPECT_EQ(files_b + 1, files.size());
  for (const auto& f : files) {
    EXPECT_TRUE(fs::equivalent(a + "/" + f, b + "/" + f)) << f << ": a link, not a second copy";
    EXPECT_EQ(test::readFile(b + "/" + f), test::readFile(alone + "/" + f)) << f;
  }
  EXPECT_EQ(readCaptureLog(b).size(), readCaptureLog(alone).size());
  EXPECT_EQ(numbers(b), numbers(alone));
}

TEST(Missions, RunsThatShareAFlightMustDifferOnlyInTheModeller) {
  const std::vector<Override> o = {{"termination.max_views", "1"}};
  auto other = o;
  other.push_back({"scorer.sigma", "0.2"});
  const std::vector<MissionConfig> configs = {
      loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry(), o),
      loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry(), other)};
  const std::string a = test::tempDir("variant_bad_a"), b = test::tempDir("variant_bad_b");
  try {
    runMissions(configs, {a, b}, test::registry(), RunOptions{});
    FAIL() << "configs with different scorers shared a flight";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("differs in 'scorer'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(a + "/summary.json")) << "refused before anything is written";
  EXPECT_THROW(runMissions({configs[0], configs[0]}, {a, a}, test::registry(), RunOptions{}), ConfigError)
      << "two runs into one folder";
}

// A modeller that throws fails its own run only: the flight's other runs are written whole, and
// the error comes back once they are.
TEST(Missions, AModellerThatThrowsFailsItsOwnRunOnly) {
  const PluginRegistry reg({VANTAGE_TEST_PLUGIN_DIR, std::string(VANTAGE_TEST_PLUGIN_ROOT) + "/throws"});
  const std::vector<Override> flight = {{"termination.max_views", "1"}, {"output.save_clouds", "false"}};
  auto throwing = flight, quick = flight;
  throwing.push_back({"modeler", "{type: test_modeler_throws}"});
  quick.push_back({"modeler.use_help_clouds", "false"});
  quick.push_back({"modeler.mesh", "none"});
  const std::vector<MissionConfig> configs = {loadConfig(test::sourcePath("configs/thesis.yaml"), reg, throwing),
                                              loadConfig(test::sourcePath("configs/thesis.yaml"), reg, quick)};
  const std::string bad = test::tempDir("variant_throws"), good = test::tempDir("variant_good");
  // The plugin's own exception, named as the plugin's (not an internal error of Vantage).
  constexpr const char* kWhy = "modeler 'test_modeler_throws' failed while modelling the captures: the disk is full";
  try {
    runMissions(configs, {bad, good}, reg, RunOptions{});
    FAIL() << "the throwing modeller's error was not rethrown";
  } catch (const PluginError& e) {
    EXPECT_STREQ(e.what(), kWhy);
  }
  const auto summary = [](const std::string& dir) {
    std::ifstream in(dir + "/summary.json");
    return nlohmann::json::parse(in);
  };
  EXPECT_EQ(summary(bad)["status"], "failed");
  EXPECT_EQ(summary(bad)["reason"], kWhy);
  EXPECT_FALSE(fs::exists(bad + "/model.ply"));
  EXPECT_EQ(summary(good)["status"], "success");
  EXPECT_TRUE(fs::exists(good + "/model.ply"));
  EXPECT_EQ(numbers(good), [&] {
    const std::string alone = test::tempDir("variant_good_alone");
    RunOptions opt;
    opt.out_dir = alone;
    runMission(configs[1], reg, opt);
    return numbers(alone);
  }()) << "the run after the failed one is the run alone";
}
