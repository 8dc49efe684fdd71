#include "vantage/experiments/labs.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "vantage/config.hpp"
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/mission.hpp"
#include "vantage/plugin_factory.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/look_at.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/world_model.hpp"
#include "vantage/yaml_file.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

const std::vector<LabInfo>& labs() {
  static const std::vector<LabInfo> all = {
      {1, "Your first scorer", "lab1-first-scorer", "scorers lab_unknown_count and lab_entropy"},
      {2, "The thesis' Gaussian against entropy", "lab2-gaussian-vs-entropy", "a sweep, its report, answers.yaml"},
      {3, "Write an optimizer", "lab3-optimizer", "optimizer lab_compass_search"},
      {4, "A path planner with collision checks", "lab4-path-planner", "path planner lab_astar"},
      {5, "Noise: a model from noisy poses", "lab5-noise", "modeler lab_fuse"},
  };
  return all;
}

int LabResult::passed() const {
  int n = 0;
  for (const auto& c : checks) n += c.passed;
  return n;
}

namespace {

std::string num(double v, int precision = 6) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

// What every lab's checks share: the registry over the student's folder, and the record.
class Grader {
 public:
  Grader(LabResult& result, const std::string& work_dir)
      : result_(result), work_dir_(work_dir), registry_(searchPath(result.plugin_dir)) {}

  bool check(const std::string& name, bool ok, const std::string& detail) {
    result_.checks.push_back({name, ok, detail});
    return ok;
  }

  /// The student's plugin, loaded from their folder (not an installed one of the same name).
  const PluginInfo* plugin(Role role, const std::string& name) {
    const PluginInfo* info = registry_.tryFind(role, name);
    const std::string what = std::string(toString(role)) + " " + name + " is built and loads";
    if (info && fs::path(info->library).parent_path() == fs::path(result_.plugin_dir)) {
      check(what, true, info->library);
      return info;
    }
    std::string why = info ? "found only at " + info->library + ", outside " + result_.plugin_dir
                           : "no plugin '" + name + "' in " + result_.plugin_dir;
    for (const auto& p : registry_.problems())
      if (fs::path(p.library).parent_path() == fs::path(result_.plugin_dir))
        why += "; " + p.library + " did not load: " + p.error;
    check(what, false,
          why +
              ". Build the lab first (cmake --build build) and point --dir at its build folder; the export "
              "macro's first argument must be '" +
              name + "'.");
    return nullptr;
  }

  const PluginRegistry& registry() const { return registry_; }
  const std::string& workDir() const { return work_dir_; }
  const std::string& folder() const { return result_.plugin_dir; }

 private:
  static std::vector<std::string> searchPath(const std::string& dir) {
    std::vector<std::string> dirs{dir};
    for (const auto& d : PluginRegistry::defaultSearchPath()) dirs.push_back(d);
    return dirs;
  }
  LabResult& result_;
  std::string work_dir_;
  PluginRegistry registry_;
};

/// Scores `views` with a plugin of the registry; the student's exceptions become the message.
bool scoreViews(const PluginRegistry& reg, const PlanningContext& ctx, const std::string& type, const std::string& yaml,
                const std::vector<View>& views, std::vector<double>& scores, std::string& error) {
  try {
    PluginFactory f(reg, ctx);
    auto s = f.scorer(f.config(Role::Scorer, type, yaml));
    scores.assign(views.size(), 0.0);
    s->scoreBatch(views, scores);
    return true;
  } catch (const std::exception& e) {
    error = type + " threw: " + e.what();
    return false;
  }
}

/// Flies a mission from YAML text into work_dir/name; the summary, or the error in `error`.
bool fly(const Grader& g, const std::string& name, const std::string& yaml, MissionSummary& out, std::string& error) {
  try {
    const MissionConfig cfg = parseConfig(yaml, "<lab check " + name + ">", g.registry());
    RunOptions opt;
    opt.out_dir = (fs::path(g.workDir()) / name).string();
    opt.overwrite = true;
    out = runMission(cfg, g.registry(), opt);
    if (out.status != MissionStatus::Success) {
      error = std::string("the mission ended '") + toString(out.status) + "': " + out.reason;
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

// ---------------------------------------------------------------------------------------------
// Lab 1: a 4 x 4 x 4 target of 2.5 cm cells at x in [1.0, 1.1], seen along +x by a 4 x 4-pixel
// camera at (0, 0, 1): each of its 16 rays stays in one column of 4 cells (the pixel rays spread
// by 0.025 m at x = 1.05, less than a cell at either end), so the answers are counts by hand.

struct HandMap {
  std::string name;
  std::function<void(WorldModel&)> edit;
  double unknown;  // expected lab_unknown_count
  double entropy;  // expected lab_entropy, bits
  std::string hint;
};

double entropyBits(double p) { return -(p * std::log2(p) + (1 - p) * std::log2(1 - p)); }

std::vector<HandMap> lab1Maps() {
  // The probabilities a cell takes after OctoMap updates with hit 0.7 / miss 0.4.
  const double free_once = 0.4, occupied = 0.9, ambiguous = 0.518;  // 0.518: two hits, four misses
  auto layer = [](double x, double p) {
    return [x, p](WorldModel& m) {
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) m.setCell({x, -0.0375 + 0.025 * j, 0.9625 + 0.025 * k}, p);
    };
  };
  return {
      {"empty map (every cell never observed)", [](WorldModel&) {}, 64, 64,
       "16 rays each cross 4 never-observed cells. A never-observed cell has P exactly 0.5; "
       "your kernel must return 1 for it"},
      {"front layer observed free (P = 0.4)", layer(1.0125, free_once), 48, 48 + 16 * entropyBits(free_once),
       "a cell a ray has passed through once has P = 0.4: it was observed, so it is not unknown; "
       "its entropy is H(0.4) = 0.971 bits"},
      {"third layer ambiguous (P = 0.518: two hits, four misses)", layer(1.0625, ambiguous), 48,
       48 + 16 * entropyBits(ambiguous),
       "P = 0.518 is close to 0.5 but the cell was observed six times: unknown means exactly 0.5, "
       "not near it"},
      {"one occupied cell (P = 0.9) in the second layer",
       [occupied](WorldModel& m) {
         m.setCell({1.0375, 0.0125, 1.0125}, occupied);
       },
       61, 61 + entropyBits(occupied),
       "the ray through the occupied cell counts the first cell and the occupied one (P = 0.9 > T = 0.8 "
       "stops it), so it loses the 2 cells behind"},
      {"an obstacle in front of the target (outside it)",
       [](WorldModel& m) {
         m.setCell({0.5125, 0.0125, 1.0125}, 0.95);
       },
       48, 48,
       "at x = 0.5 the rays are only 1.2 cm apart, so the occupied cell there (outside the target) "
       "stops 2 x 2 of them before they reach the target: 12 rays x 4 cells remain"},
  };
}

PlanningContext lab1Context(const WorldModel& map) {
  CameraModel cam = CameraModel::fromFov(2 * std::atan(0.05 / 1.05) * 180 / kPi, 2 * std::atan(0.05 / 1.05) * 180 / kPi,
                                         4, 4, 0.1, 3.0);
  cam.ray_step_px = 1;
  const TargetVolume target({{1.05, 0, 1.0}, 0.05, 0.1}, 1.0, TargetVolume::Shape::PerAxis);
  UavModel uav;
  uav.start = View({0, 0, 1.0}, 0, 0);
  return PlanningContext(map, cam, target, Box3d(Eigen::Vector3d(-1, -1, 0.1), Eigen::Vector3d(2, 1, 2)), uav, 1, 1);
}

// A realistic map over the thesis' 0.3 m target: cells drawn from the values OctoMap updates give.
WorldModel lab1RandomMap() {
  WorldModel map;
  std::mt19937_64 rng(2017);
  const double values[] = {0.4, 0.3077, 0.2289, 0.7, 0.8448, 0.518, 0.1192, 0.971, 0.6087};
  std::uniform_int_distribution<int> pick(-4, 8);  // a negative pick leaves the cell unknown
  for (double x = -0.1625; x < 0.17; x += 0.025)
    for (double y = -0.1625; y < 0.17; y += 0.025)
      for (double z = 0.8375; z < 1.17; z += 0.025)
        if (const int i = pick(rng); i >= 0) map.setCell({x, y, z}, values[i]);
  map.finishEdits();
  return map;
}

std::vector<View> ringViews() {
  std::vector<View> v;
  for (double r : {0.9, 1.4})
    for (double h : {0.6, 1.0, 1.5})
      for (int a = 0; a < 12; ++a) {
        const double t = 2 * kPi * a / 12 + 0.1 * h;
        v.push_back(lookAt({r * std::cos(t), r * std::sin(t), h}, {0, 0, 1.0}));
      }
  return v;
}

// What lab 1 grades: the student's two C++ plugins, or in the lab's Python variant their two
// numpy functions in lab1_gains.py, run by the shipped python scorer (docs/labs/lab1-first-scorer/python/).
struct Lab1Scorer {
  std::string name;  ///< as the checks call it
  std::string type, yaml;
  bool present = false;
};

std::array<Lab1Scorer, 2> lab1Scorers(Grader& g) {
  const fs::path py = fs::path(g.folder()) / "lab1_gains.py";
  if (fs::exists(py)) {
    g.check("lab1_gains.py is in " + g.folder() + " (the Python variant)", true, py.string());
    std::string quoted;  // YAML single quotes: '' stands for '
    for (char c : g.folder()) quoted += c == '\'' ? std::string("''") : std::string(1, c);
    auto spec = [&](const std::string& function) {
      return Lab1Scorer{"lab1_gains." + function, "python",
                        "{module: lab1_gains, function: " + function + ", path: '" + quoted + "'}", true};
    };
    return {spec("unknown_count"), spec("entropy")};
  }
  return {Lab1Scorer{"lab_unknown_count", "lab_unknown_count", "{}",
                     g.plugin(Role::Scorer, "lab_unknown_count") != nullptr},
          Lab1Scorer{"lab_entropy", "lab_entropy", "{}", g.plugin(Role::Scorer, "lab_entropy") != nullptr}};
}

std::string scorerYaml(const Lab1Scorer& s) {
  return s.yaml == "{}" ? "{type: " + s.type + "}" : "{type: " + s.type + ", " + s.yaml.substr(1);
}

void lab1(Grader& g) {
  const auto scorers = lab1Scorers(g);
  const Lab1Scorer &count = scorers[0], &entropy = scorers[1];
  const bool have_count = count.present, have_entropy = entropy.present;
  const View view({0, 0, 1.0}, 0, 0);
  for (const HandMap& hm : lab1Maps()) {
    WorldModel map;
    hm.edit(map);
    map.finishEdits();
    const PlanningContext ctx = lab1Context(map);
    for (int part = 0; part < 2; ++part) {
      if (!(part == 0 ? have_count : have_entropy)) continue;
      const Lab1Scorer& mine = part == 0 ? count : entropy;
      const double want = part == 0 ? hm.unknown : hm.entropy;
      std::vector<double> s;
      std::string err;
      const std::string name = mine.name + ", " + hm.name;
      if (!scoreViews(g.registry(), ctx, mine.type, mine.yaml, {view}, s, err)) {
        g.check(name, false, err);
        continue;
      }
      const bool ok = std::abs(s[0] - want) <= 1e-4 * std::max(1.0, want);
      g.check(name, ok,
              "expected " + num(want) + ", got " + num(s[0]) +
                  (ok ? "" : ". Hint: " + (part == 0 ? hm.hint : hm.hint + "; H(p) = -p log2 p - (1-p) log2 (1-p)")));
    }
  }

  // Against the shipped scorers on 72 views of a realistic map: the gaussian with sigma 0.001 and
  // k = sqrt(2 pi) 0.001 is 1 at P = 0.5 and below 1e-20 at every observed value, a count.
  const WorldModel map = lab1RandomMap();
  CameraModel cam = CameraModel::primesense();
  UavModel uav;
  uav.start = View({2, 0, 0.5}, kPi, 0);
  const PlanningContext ctx(map, cam, TargetVolume({{0, 0, 1.0}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube),
                            Box3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(3, 3, 3)), uav, 1, 2);
  const std::vector<View> views = ringViews();
  const struct {
    const Lab1Scorer& student;
    const char* reference;
    const char* yaml;
  } pairs[] = {{count, "gaussian", "{sigma: 0.001, k: 0.0025066282746310002}"}, {entropy, "entropy", "{}"}};
  for (const auto& p : pairs) {
    if (!p.student.present) continue;
    std::vector<double> mine, ref;
    std::string err;
    const std::string name = p.student.name + " equals the shipped " + p.reference + " on " +
                             std::to_string(views.size()) + " views of a realistic map";
    if (!scoreViews(g.registry(), ctx, p.student.type, p.student.yaml, views, mine, err) ||
        !scoreViews(g.registry(), ctx, p.reference, p.yaml, views, ref, err)) {
      g.check(name, false, err);
      continue;
    }
    std::size_t worst = 0;
    double worst_rel = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const double rel = std::abs(mine[i] - ref[i]) / std::max(1.0, std::abs(ref[i]));
      if (rel > worst_rel) worst_rel = rel, worst = i;
    }
    g.check(name, worst_rel <= 1e-6,
            "largest relative difference " + num(worst_rel, 3) + " (view " + std::to_string(worst) + ": yours " +
                num(mine[worst], 10) + ", shipped " + num(ref[worst], 10) + ")" +
                (worst_rel <= 1e-6 ? "" : ". Hint: compute in double; count only exactly-unknown cells"));
  }

  // A short mission: the student's scorer must fly the views the shipped count flies.
  if (!have_count) return;
  const std::string base =
      "seed: 1\nscene: {name: thesis_validation}\ntarget: {scale: 1.5, shape: cube}\n"
      "termination: {max_views: 3}\nexecutor: {type: sim_uav, positioning: none}\n"
      "modeler: {type: pose_icp, method: none}\noutput: {save_clouds: false}\n";
  MissionSummary mine, ref;
  std::string err;
  const std::string name = "a 3-view thesis mission with " + count.name + " flies the views the shipped count flies";
  if (!fly(g, "lab1_yours", "name: lab1_yours\n" + base + "scorer: " + scorerYaml(count) + "\n", mine, err) ||
      !fly(g, "lab1_reference",
           "name: lab1_reference\n" + base + "scorer: {type: gaussian, sigma: 0.001, k: 0.0025066282746310002}\n", ref,
           err)) {
    g.check(name, false, err);
    return;
  }
  std::string steps;
  bool same = mine.iterations.size() == ref.iterations.size();
  for (std::size_t i = 0; i < std::min(mine.iterations.size(), ref.iterations.size()); ++i) {
    const Eigen::Vector3d a = mine.iterations[i].chosen.position_m, b = ref.iterations[i].chosen.position_m;
    same = same && (a - b).norm() < 1e-6;
    steps += "; view " + std::to_string(i + 1) + ": yours (" + num(a.x(), 3) + ", " + num(a.y(), 3) + ", " +
             num(a.z(), 3) + "), shipped (" + num(b.x(), 3) + ", " + num(b.y(), 3) + ", " + num(b.z(), 3) + ")";
  }
  g.check(name, same,
          "unknown cells " + std::to_string(mine.unknown_cells_initial) + " -> " +
              std::to_string(mine.unknown_cells_final) + " (shipped: -> " + std::to_string(ref.unknown_cells_final) +
              ")" + steps + "; look at it: vantage view " + g.workDir() + "/lab1_yours");
}

// ---------------------------------------------------------------------------------------------
// Lab 2: no code, an experiment. The student's own sweep (results/lab2 in the lab folder) is the
// measurement; answers.yaml holds the numbers read from its report and runs, and the words.

struct SweepRunFiles {
  std::string scorer, status;
  std::uint64_t seed = 0;
  double unknown_final = 0;
  std::vector<Eigen::Vector3d> chosen;  // per iteration
};

std::vector<Eigen::Vector3d> chosenViews(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::vector<Eigen::Vector3d> out;
  if (!std::getline(in, line)) return out;
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  auto col = [&](const std::string& n) { return std::size_t(std::find(head.begin(), head.end(), n) - head.begin()); };
  const std::size_t x = col("x"), y = col("y"), z = col("z");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (std::max({x, y, z}) >= f.size()) break;
    out.emplace_back(std::stod(f[x]), std::stod(f[y]), std::stod(f[z]));
  }
  return out;
}

std::vector<SweepRunFiles> sweepRuns(const fs::path& runs) {
  std::vector<SweepRunFiles> out;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(runs, ec)) {
    if (!fs::exists(d.path() / "summary.json")) continue;
    try {
      std::ifstream in(d.path() / "summary.json");
      const auto j = nlohmann::json::parse(in);
      SweepRunFiles r;
      r.scorer = j.at("plugins").at("scorer").get<std::string>();
      r.status = j.at("status").get<std::string>();
      r.seed = j.at("seed").get<std::uint64_t>();
      r.unknown_final = j.at("unknown_cells_final").get<double>();
      r.chosen = chosenViews(d.path() / "iterations.csv");
      out.push_back(r);
    } catch (const std::exception&) {
      // a run folder of another kind: not this sweep's
    }
  }
  return out;
}

void lab2(Grader& g, const fs::path& lab) {
  const fs::path sweep = lab / "results" / "lab2";
  const auto runs = sweepRuns(sweep / "runs");
  std::map<std::string, std::vector<const SweepRunFiles*>> by;
  int ok = 0;
  for (const auto& r : runs) {
    by[r.scorer].push_back(&r);
    ok += r.status == "success";
  }
  const bool complete = ok == 6 && by["gaussian"].size() == 3 && by["entropy"].size() == 3;
  if (!g.check("the sweep ran: gaussian and entropy, 3 seeds each, every run a success", complete,
               std::to_string(runs.size()) + " runs found in " + (sweep / "runs").string() + ", " + std::to_string(ok) +
                   " succeeded" +
                   (complete ? "" : ". Hint: in the lab folder, vantage sweep lab2_sweep.yaml --out results/lab2")))
    return;
  g.check(
      "the report was written", fs::exists(sweep / "report" / "summary.md"),
      (sweep / "report" / "summary.md").string() +
          (fs::exists(sweep / "report" / "summary.md") ? "" : " is missing. Hint: vantage report results/lab2 --html"));

  YAML::Node a;
  try {
    a = loadYamlFile((lab / "answers.yaml").string(), "answers file");
  } catch (const std::exception& e) {
    g.check("answers.yaml reads", false, e.what());
    return;
  }
  auto mean = [&](const std::string& scorer) {
    double m = 0;
    for (const auto* r : by[scorer]) m += r->unknown_final / 3;
    return m;
  };
  for (const std::string scorer : {"gaussian", "entropy"}) {
    const double want = mean(scorer);
    const YAML::Node v = a[scorer] ? a[scorer]["unknown_cells_final"] : YAML::Node();
    const std::string name = scorer + ".unknown_cells_final (the mean over the 3 seeds)";
    double got = 0;
    bool number = false;
    try {
      if (v && v.IsScalar()) got = v.as<double>(), number = true;
    } catch (const YAML::Exception&) {
    }
    const bool right = number && std::abs(got - want) <= std::max(1.0, 0.005 * want);
    g.check(name, right,
            !number ? "not answered (a number). Hint: the report's table has a row per scorer and a column "
                      "unknown_cells_final"
            : right ? "yours " + num(got) + ", measured " + num(want)
                    : "yours " + num(got) + ", your sweep measured " + num(want) +
                          ". Hint: the mean of the three seeds' summary.json unknown_cells_final");
  }
  const std::string fewer = mean("gaussian") < mean("entropy") ? "gaussian" : "entropy";
  const std::string said = a["fewer_unknown"] && a["fewer_unknown"].IsScalar() ? a["fewer_unknown"].Scalar() : "";
  g.check("fewer_unknown", said == fewer,
          said.empty() ? "not answered (gaussian or entropy)"
                       : "yours " + said + (said == fewer ? "" : "; your sweep says " + fewer));

  const SweepRunFiles *ga = nullptr, *en = nullptr;
  for (const auto* r : by["gaussian"]) ga = r->seed == 1 ? r : ga;
  for (const auto* r : by["entropy"]) en = r->seed == 1 ? r : en;
  int differ = -1;
  if (ga && en)
    for (std::size_t i = 0; i < std::min(ga->chosen.size(), en->chosen.size()) && differ < 0; ++i)
      if ((ga->chosen[i] - en->chosen[i]).norm() > 1e-3) differ = int(i);
  const YAML::Node fd = a["first_differing_view"];
  std::string fd_text = fd && fd.IsScalar() ? fd.Scalar() : "";
  const std::string want_fd = differ < 0 ? "none" : std::to_string(differ);
  g.check("first_differing_view (seed 1)", fd_text == want_fd,
          fd_text.empty() ? "not answered (an iteration number, or none)"
                          : "yours " + fd_text +
                                (fd_text == want_fd ? ""
                                                    : "; in your runs it is " + want_fd +
                                                          ". Hint: compare the x, y, z columns of the two seed-1 runs' "
                                                          "iterations.csv, row by row"));
  for (const std::string key : {"why_same_first_view", "why_different_later"}) {
    const std::string text = a[key] && a[key].IsScalar() ? a[key].Scalar() : "";
    std::size_t words = 0;
    std::stringstream ws(text);
    for (std::string w; ws >> w;) ++words;
    g.check(key + " (your teaching assistant reads it)", words >= 15,
            std::to_string(words) + " words" + (words >= 15 ? "" : "; write at least a few sentences (15 words)"));
  }
}

// ---------------------------------------------------------------------------------------------
// Lab 3: score landscapes known in closed form, so that the optimum is known exactly. The
// checker's own scorer and collision checker stand in for the mission's and record every call.

class LandscapeScorer : public Scorer {
 public:
  explicit LandscapeScorer(std::function<double(const Eigen::Vector3d&)> f) : f_(std::move(f)) {}
  void configure(const PlanningContext&) override {}
  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    for (std::size_t i = 0; i < views.size(); ++i) {
      scores[i] = f_(views[i].position_m);
      scored.push_back(views[i].position_m);
    }
  }
  double at(const Eigen::Vector3d& p) const { return f_(p); }
  std::vector<Eigen::Vector3d> scored;

 private:
  std::function<double(const Eigen::Vector3d&)> f_;
};

class SphereObstacle : public CollisionChecker {
 public:
  SphereObstacle(const Box3d& ws, const Eigen::Vector3d& c, double r) : ws_(ws), c_(c), r_(r) {}
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override { return ws_.contains(p) && (p - c_).norm() > r_; }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    for (int i = 0; i <= 100; ++i)
      if (!isFree(a + (b - a) * (i / 100.0))) return false;
    return true;
  }

 private:
  Box3d ws_;
  Eigen::Vector3d c_;
  double r_;
};

std::string vec(const Eigen::Vector3d& p) {
  return "(" + num(p.x(), 4) + ", " + num(p.y(), 4) + ", " + num(p.z(), 4) + ")";
}

// What every optimizer owes its caller, whatever the landscape: the scores it reports are the
// scorer's, `evaluations` counts the views it had scored, each of them is in `evaluated`, and no
// view the collision checker refuses was scored or returned.
std::string bookkeeping(const OptimizerResult& r, const LandscapeScorer& s, const CollisionChecker& c,
                        const std::vector<View>& initial) {
  if (r.seed_index < 0 || std::size_t(r.seed_index) >= initial.size())
    return "seed_index " + std::to_string(r.seed_index) + " is not an index of the initial views";
  if (r.evaluations != s.scored.size())
    return "evaluations says " + std::to_string(r.evaluations) + " but the scorer scored " +
           std::to_string(s.scored.size()) + " views";
  if (std::abs(r.best_score - s.at(r.best.position_m)) > 1e-9)
    return "best_score " + num(r.best_score, 10) + " is not the score of the best view " + vec(r.best.position_m) +
           " (" + num(s.at(r.best.position_m), 10) + ")";
  if (!c.isFree(r.best.position_m)) return "the best view " + vec(r.best.position_m) + " collides";
  for (const auto& p : s.scored)
    if (!c.isFree(p)) return "the view at " + vec(p) + " was scored though the UAV cannot be there: check isFree first";
  std::size_t scored = 0;
  for (const auto& e : r.evaluated) {
    if (e.kind == ViewKind::Rejected) {
      if (c.isFree(e.view.position_m)) return "a free view " + vec(e.view.position_m) + " is marked Rejected";
      continue;
    }
    ++scored;
    if (std::abs(e.score - s.at(e.view.position_m)) > 1e-9)
      return "evaluated lists " + vec(e.view.position_m) + " with score " + num(e.score, 10) + ", the scorer gave " +
             num(s.at(e.view.position_m), 10);
  }
  if (scored != s.scored.size())
    return "evaluated lists " + std::to_string(scored) + " scored views, the scorer scored " +
           std::to_string(s.scored.size());
  return "";
}

void lab3(Grader& g) {
  if (!g.plugin(Role::Optimizer, "lab_compass_search")) return;
  WorldModel map;
  UavModel uav;
  const Box3d ws(Eigen::Vector3d(-3, -3, 0.2), Eigen::Vector3d(3, 3, 3));
  const PlanningContext ctx(map, CameraModel::primesense(),
                            TargetVolume({{0, 0, 1.0}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube), ws, uav, 1, 1);
  // A smooth peak of height 100 and width 0.3 m at p*, off every lattice the search could walk.
  const Eigen::Vector3d peak(0.337, -0.213, 1.271);
  auto bowl = [peak](const Eigen::Vector3d& p) { return 100.0 * std::exp(-(p - peak).squaredNorm() / (2 * 0.09)); };
  std::vector<View> initial;
  for (int i = 0; i < 8; ++i) {
    const double t = 2 * kPi * i / 8;
    initial.push_back(lookAt({std::cos(t), std::sin(t), 1.0}, {0, 0, 1.0}));
  }
  struct Case {
    std::string name;
    std::string yaml;
    double obstacle_r;       // a sphere around the peak the UAV may not enter; 0: none
    double within_m;         // the best view lies this close to the peak (0: not checked)
    double min_score;        // the best view scores at least this (0: not checked)
    std::size_t max_scored;  // the scorer may be called for at most this many views
    std::string hint;
  };
  const Case cases[] = {
      {"climbs to a peak at " + vec(peak), "{}", 0, 0.025, 0, 500,
       "start from the best initial view and poll +- step along each axis; when no neighbour improves, halve "
       "the step (down to min_step_m = 0.0125 m): the peak lies between the points a fixed 0.1 m lattice reaches"},
      {"stops at the obstacle around the peak (a 0.15 m sphere the UAV may not enter)", "{}", 0.15, 0, 80, 500,
       "views inside the obstacle must be rejected (isFree) and never scored, and the search goes on around them"},
      {"keeps to max_evaluations: 30", "{max_evaluations: 30}", 0, 0, 0, 30,
       "stop polling when the views scored reach max_evaluations"},
  };
  for (const Case& c : cases) {
    LandscapeScorer scorer(bowl);
    SphereObstacle collision(ws, peak, c.obstacle_r);
    OptimizerResult r;
    std::vector<double> s0;
    for (const auto& v : initial) s0.push_back(bowl(v.position_m));
    try {
      PluginFactory f(g.registry(), ctx);
      auto opt = f.optimizer(f.config(Role::Optimizer, "lab_compass_search", c.yaml), scorer, collision);
      r = opt->optimize(initial, s0);
    } catch (const std::exception& e) {
      g.check(c.name, false, std::string("lab_compass_search threw: ") + e.what());
      continue;
    }
    std::string problem = bookkeeping(r, scorer, collision, initial);
    const double d = (r.best.position_m - peak).norm();
    if (problem.empty() && r.seed_index != bestIndex(s0))
      problem = "seed_index " + std::to_string(r.seed_index) + ", but the best initial view is " +
                std::to_string(bestIndex(s0));
    if (problem.empty() && scorer.scored.size() > c.max_scored)
      problem = std::to_string(scorer.scored.size()) + " views scored, more than " + std::to_string(c.max_scored);
    if (problem.empty() && c.within_m > 0 && d > c.within_m)
      problem = "the best view is " + num(d, 3) + " m from the peak, expected within " + num(c.within_m, 3) + " m";
    if (problem.empty() && c.min_score > 0 && r.best_score < c.min_score)
      problem = "best score " + num(r.best_score, 4) + ", expected at least " + num(c.min_score, 4);
    g.check(c.name, problem.empty(),
            "best " + vec(r.best.position_m) + " scores " + num(r.best_score, 5) + ", " + num(d, 3) +
                " m from the peak, " + std::to_string(r.evaluations) + " views scored" +
                (problem.empty() ? "" : ": " + problem + ". Hint: " + c.hint));
  }

  // The thesis' first step on the same map: yours, hill climbing, and the exhaustive grid's maximum.
  const std::string base =
      "seed: 1\nscene: {name: thesis_validation}\ntarget: {scale: 1.5, shape: cube}\n"
      "termination: {max_views: 1}\nexecutor: {type: sim_uav, positioning: none}\n"
      "modeler: {type: pose_icp, method: none}\noutput: {save_clouds: false, save_map: false}\n";
  const char* optimizers[] = {"lab_compass_search", "hill_climb", "exhaustive_grid"};
  MissionSummary runs[3];
  for (int i = 0; i < 3; ++i) {
    std::string err;
    const std::string name = std::string("lab3_") + optimizers[i];
    if (!fly(g, name, "name: " + name + "\n" + base + "optimizer: {type: " + optimizers[i] + "}\n", runs[i], err) ||
        runs[i].iterations.empty()) {
      g.check(std::string("the thesis' first step with ") + optimizers[i], false, err);
      return;
    }
  }
  const double best = runs[2].iterations[0].chosen_score;
  std::string table;
  for (int i = 0; i < 3; ++i)
    table += std::string(i ? "; " : "") + optimizers[i] + " " + num(runs[i].iterations[0].chosen_score, 7) + " (" +
             num(100 * runs[i].iterations[0].chosen_score / best, 4) + " %) after " +
             std::to_string(runs[i].iterations[0].views_evaluated) + " views";
  const double mine = runs[0].iterations[0].chosen_score;
  g.check("the thesis' first step: at least 95 % of the exhaustive grid's best score", mine >= 0.95 * best,
          table + (mine >= 0.95 * best ? "" : ". Hint: the search stopped early; does it poll every axis and refine?"));
}

// ---------------------------------------------------------------------------------------------
// Lab 4: a 4 x 4 x 2 m workspace on a 5 cm map, the shipped octomap_clearance checker with
// 0.2 m clearance. A wall at x in [0, 0.05], y in [-1, 1], from the floor to above the workspace,
// stands between (-1.5, 0, 1) and (1.5, 0, 1): a path must cross the plane x = 0.025 with
// |y| > 0.975 + 0.2 (the wall's last cell centre plus the clearance), so it is at least
// |(-1.5, 0) - (0.025, 1.175)| + |(0.025, 1.175) - (1.5, 0)| = 1.925 + 1.886 = 3.811 m long.

constexpr double kWallBound = 3.811;

void addWall(WorldModel& m) {
  for (double y = -0.975; y < 1.0; y += 0.05)
    for (double z = 0.025; z < 2.5; z += 0.05) m.setCell({0.025, y, z}, 0.97);
}
void addCage(WorldModel& m, const Eigen::Vector3d& c, double half) {
  for (double x = -half; x <= half + 1e-9; x += 0.05)
    for (double y = -half; y <= half + 1e-9; y += 0.05)
      for (double z = -half; z <= half + 1e-9; z += 0.05)
        if (std::abs(std::abs(x) - half) < 1e-9 || std::abs(std::abs(y) - half) < 1e-9 ||
            std::abs(std::abs(z) - half) < 1e-9)
          m.setCell(c + Eigen::Vector3d(x, y, z), 0.97);
}

void lab4(Grader& g) {
  if (!g.plugin(Role::PathPlanner, "lab_astar")) return;
  MapOptions mo;
  mo.resolution_m = 0.05;
  WorldModel map(mo);
  addWall(map);
  const Eigen::Vector3d cage(1.5, 1.5, 1.0);
  addCage(map, cage, 0.375);
  map.finishEdits();
  UavModel uav;
  uav.start = View({-1.5, 0, 1}, 0, 0);
  const Box3d ws(Eigen::Vector3d(-2, -2, 0.2), Eigen::Vector3d(2, 2, 2.2));
  const PlanningContext ctx(map, CameraModel::primesense(),
                            TargetVolume({{-1.5, -1.5, 1.0}, 0.1, 0.2}, 1.0, TargetVolume::Shape::Cube), ws, uav, 1, 1);
  PluginFactory f(g.registry(), ctx);
  std::shared_ptr<CollisionChecker> collision;
  std::shared_ptr<PathPlanner> planner;
  try {
    collision = f.collisionChecker(
        f.config(Role::CollisionChecker, "octomap_clearance", "{clearance_m: 0.2, unknown_is_occupied: false}"));
    planner = f.pathPlanner(f.config(Role::PathPlanner, "lab_astar"), *collision);
  } catch (const std::exception& e) {
    g.check("lab_astar configures", false, e.what());
    return;
  }

  struct Case {
    std::string name;
    Eigen::Vector3d from, to;
    PlanStatus want;
    double min_len, max_len;  // for a success
    std::string hint;
  };
  const Case cases[] = {
      {"free space: (-1.5, -1.5, 1) to (1.5, -1.5, 1), nothing between",
       {-1.5, -1.5, 1},
       {1.5, -1.5, 1},
       PlanStatus::Success,
       3.0 - 1e-6,
       3.0 * 1.05,
       "with nothing in the way the path should be (nearly) the straight line: try the straight segment "
       "first, or shorten the grid path with line-of-sight checks"},
      {"a wall between: (-1.5, 0, 1) to (1.5, 0, 1)",
       {-1.5, 0, 1},
       {1.5, 0, 1},
       PlanStatus::Success,
       kWallBound * 0.995,
       kWallBound * 1.15,
       "the shortest way keeps 0.2 m from the wall's end and is 3.811 m; check every segment you add with "
       "isSegmentFree, and shorten corners with line-of-sight checks"},
      {"over the floor and back: (-1.5, 0, 0.3) to (1.5, 0, 2.1)",
       {-1.5, 0, 0.3},
       {1.5, 0, 2.1},
       PlanStatus::Success,
       0,
       99,
       "the path must stay inside the workspace (z in [0.2, 2.2])"},
      {"a goal inside a closed cage",
       {-1.5, 0, 1},
       cage,
       PlanStatus::Blocked,
       0,
       0,
       "the cage around (1.5, 1.5, 1) has no opening: when the search runs out of grid nodes, return "
       "PlanStatus::Blocked"},
      {"a goal inside the wall",
       {-1.5, 0, 1},
       {0.025, 0.5, 1},
       PlanStatus::InvalidGoal,
       0,
       0,
       "check the goal with isFree first and return PlanStatus::InvalidGoal"},
  };
  for (const Case& c : cases) {
    PlanRequest req;
    req.start = View(c.from, 0, 0);
    req.goal = View(c.to, 1.0, 0.2);
    PlanResult r;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r = planner->plan(req);
    } catch (const std::exception& e) {
      g.check(c.name, false, std::string("lab_astar threw: ") + e.what());
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string got = std::string("status ") + toString(r.status) + " in " + num(secs * 1e3, 3) + " ms";
    if (c.want != PlanStatus::Success) {
      g.check(c.name, r.status == c.want,
              "expected " + std::string(toString(c.want)) + ", got " + got +
                  (r.status == c.want ? "" : ". Hint: " + c.hint));
      continue;
    }
    if (r.status != PlanStatus::Success || r.waypoints.empty()) {
      g.check(c.name, false, "expected a path, got " + got + (r.message.empty() ? "" : " (" + r.message + ")"));
      continue;
    }
    std::string problem;
    Eigen::Vector3d prev = c.from;
    double len = 0;
    for (std::size_t i = 0; i < r.waypoints.size() && problem.empty(); ++i) {
      const Eigen::Vector3d p = r.waypoints[i].position_m;
      if (!collision->isSegmentFree(prev, p))
        problem = "segment " + std::to_string(i) + " to (" + num(p.x(), 3) + ", " + num(p.y(), 3) + ", " +
                  num(p.z(), 3) + ") collides or leaves the workspace";
      len += (p - prev).norm();
      prev = p;
    }
    const View& last = r.waypoints.back();
    if (problem.empty() &&
        ((last.position_m - c.to).norm() > 1e-6 || std::abs(last.yaw_rad - req.goal.yaw_rad) > 1e-9 ||
         std::abs(last.tilt_rad - req.goal.tilt_rad) > 1e-9))
      problem = "the last waypoint is not the goal view (position, yaw and tilt of the request)";
    if (problem.empty() && std::abs(len - r.length_m) > 1e-6)
      problem = "length_m says " + num(r.length_m) + " m but the waypoints measure " + num(len) + " m (pathLength)";
    if (problem.empty() && (len < c.min_len || len > c.max_len))
      problem = "length " + num(len, 4) + " m, expected in [" + num(c.min_len, 4) + ", " + num(c.max_len, 4) + "]";
    g.check(c.name, problem.empty(),
            got + ", " + std::to_string(r.waypoints.size()) + " waypoints, " + num(len, 4) + " m" +
                (problem.empty() ? "" : ": " + problem + ". Hint: " + c.hint));
  }

  // A short mission around the thesis' validation object, planned by lab_astar.
  const std::string yaml =
      "name: lab4_yours\nseed: 1\nscene: {name: thesis_validation}\ntarget: {scale: 1.5, shape: cube}\n"
      "termination: {max_views: 3}\nexecutor: {type: sim_uav, positioning: none}\n"
      "modeler: {type: pose_icp, method: none}\noutput: {save_clouds: false}\npath_planner: {type: lab_astar}\n";
  MissionSummary s;
  std::string err;
  const std::string name = "a 3-view thesis mission planned by lab_astar flies every view";
  if (!fly(g, "lab4_yours", yaml, s, err)) {
    g.check(name, false, err);
    return;
  }
  g.check(name, s.main_clouds >= 3,
          std::to_string(s.main_clouds) + " views flown, " + num(s.path_length_m, 4) +
              " m in all (the loop ended: " + toString(s.termination) + (s.reason.empty() ? "" : ", " + s.reason) +
              "); look at it: vantage view " + g.workDir() + "/lab4_yours");
}

// ---------------------------------------------------------------------------------------------
// Lab 5: a modeller that places each cloud at the UAV's estimated pose, crops it to the target
// volume grown by a margin and fuses on a voxel grid. Hand-placed points whose world positions
// and voxel means are worked out in the comments; then missions without and with positioning noise.

Capture captureAt(const Pose& T, std::vector<Eigen::Vector3f> points, CaptureKind kind = CaptureKind::Main) {
  Capture c;
  c.kind = kind;
  c.points_camera = std::move(points);
  c.T_world_camera_estimated = T;
  return c;
}

Pose translation(const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

struct FuseCase {
  std::string name;
  Eigen::Vector3d target_center;  ///< the target box: this centre +- 0.05 m
  std::vector<Capture> captures;
  std::string yaml;                       ///< the modeller's parameters
  std::vector<Eigen::Vector3d> expected;  ///< the model's points, any order
  std::string hint;
};

std::vector<FuseCase> lab5Cases() {
  std::vector<FuseCase> cases;
  // A camera only moved: (0.1, 0.2, 0.3) in its frame is (0.5, 0, 1) + that in the world.
  cases.push_back({"a cloud from a camera moved to (0.5, 0, 1), not turned",
                   {0.6, 0.2, 1.3},
                   {captureAt(translation({0.5, 0, 1}), {{0.1f, 0.2f, 0.3f}})},
                   "{}",
                   {{0.6, 0.2, 1.3}},
                   "a point of the cloud is in the camera's frame: the world point is T_world_camera_estimated * p"});
  // Looking along +y (yaw 90 deg) from (1, 2, 1): the camera's x (right) is world +x, y (down)
  // world -z, z (forward) world +y, so (0.1, 0.2, 0.5) lands at (1.1, 2.5, 0.8).
  cases.push_back({"a cloud from a camera at (1, 2, 1) looking along +y",
                   {1.1, 2.5, 0.8},
                   {captureAt(View({1, 2, 1}, kPi / 2, 0).T_world_camera(), {{0.1f, 0.2f, 0.5f}})},
                   "{}",
                   {{1.1, 2.5, 0.8}},
                   "rotate as well as translate: toWorld(points, T) or T * p, not p + T.translation()"});
  // The margin: 0.04 m outside the box is kept (margin 0.05), 0.06 m is not.
  cases.push_back({"points near the target are kept, points beyond the margin dropped",
                   {0, 0, 1},
                   {captureAt(translation({0, 0, 1}), {{0, 0, 0}, {0.09f, 0, 0}, {0, 0, -0.11f}})},
                   "{}",
                   {{0, 0, 1}, {0.09, 0, 1}},
                   "keep a point when it lies inside the target box grown by crop_margin_m on every side: "
                   "(0.09, 0, 1) is 0.04 m outside the box, (0, 0, 0.89) 0.06 m"});
  // Help clouds are left out unless use_help_clouds.
  const std::vector<Capture> main_and_help = {captureAt(translation({0, 0, 1}), {{0.01f, 0, 0}}),
                                              captureAt(translation({0, 0, 1}), {{-0.01f, 0, 0}}, CaptureKind::Help)};
  cases.push_back({"the help cloud is left out by default",
                   {0, 0, 1},
                   main_and_help,
                   "{}",
                   {{0.01, 0, 1}},
                   "skip captures whose kind is CaptureKind::Help unless use_help_clouds"});
  cases.push_back({"with use_help_clouds the help cloud is fused too",
                   {0, 0, 1},
                   main_and_help,
                   "{use_help_clouds: true}",
                   {{0.01, 0, 1}, {-0.01, 0, 1}},
                   "with use_help_clouds: true every capture is fused"});
  // A 10 x 10 x 10 grid of points 1 cm apart, at 0.505 + 0.01 k: twice at the same pose it is
  // still 1000 points at 3 mm voxels; at 2 cm voxels ([0.5 + 0.02 j, ...)) each voxel holds 8,
  // whose mean is at 0.51 + 0.02 j: 125 points.
  std::vector<Eigen::Vector3f> grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) grid.emplace_back(0.005f + 0.01f * i, 0.005f + 0.01f * j, 0.005f + 0.01f * k);
  const std::vector<Capture> twice = {captureAt(translation({0.5, 0.5, 0.5}), grid),
                                      captureAt(translation({0.5, 0.5, 0.5}), grid)};
  std::vector<Eigen::Vector3d> fine, coarse;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) fine.emplace_back(0.505 + 0.01 * i, 0.505 + 0.01 * j, 0.505 + 0.01 * k);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) coarse.emplace_back(0.51 + 0.02 * i, 0.51 + 0.02 * j, 0.51 + 0.02 * k);
  cases.push_back({"two copies of a 1000-point cloud fuse to 1000 points (3 mm voxels)",
                   {0.55, 0.55, 0.55},
                   twice,
                   "{}",
                   fine,
                   "one point per voxel: the key of a point is (floor(x / voxel_m), floor(y / voxel_m), "
                   "floor(z / voxel_m)); two points with the same key become one"});
  cases.push_back({"at 2 cm voxels each model point is the mean of the 8 points of its voxel",
                   {0.55, 0.55, 0.55},
                   twice,
                   "{voxel_m: 0.02}",
                   coarse,
                   "the model point of a voxel is the mean of the points in it (sum them, count them, divide), "
                   "not the first point or the voxel's centre"});
  return cases;
}

// Each expected point matched by a model point within 1e-5 m, and as many points as expected.
std::string compareModel(const std::vector<Eigen::Vector3f>& got, const std::vector<Eigen::Vector3d>& want) {
  if (got.size() != want.size())
    return "the model has " + std::to_string(got.size()) + " point(s), expected " + std::to_string(want.size());
  for (const auto& w : want) {
    double best = 1e9;
    for (const auto& p : got) best = std::min(best, (p.cast<double>() - w).norm());
    if (best > 1e-5) return "no model point at " + vec(w) + " (the nearest is " + num(best, 3) + " m away)";
  }
  return "";
}

void lab5(Grader& g) {
  if (!g.plugin(Role::Modeler, "lab_fuse")) return;
  for (const FuseCase& c : lab5Cases()) {
    WorldModel map;
    UavModel uav;
    const PlanningContext ctx(map, CameraModel::primesense(),
                              TargetVolume({c.target_center, 0.05, 0.1}, 1.0, TargetVolume::Shape::Cube),
                              Box3d(Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 3)), uav, 1, 1);
    ModelResult r;
    try {
      PluginFactory f(g.registry(), ctx);
      r = f.modeler(f.config(Role::Modeler, "lab_fuse", c.yaml))->build(c.captures, "");
    } catch (const std::exception& e) {
      g.check(c.name, false, std::string("lab_fuse threw: ") + e.what());
      continue;
    }
    std::string problem = compareModel(r.points_world, c.expected);
    // Every fused capture is reported, at the pose it was placed with, as not refined.
    std::size_t fused = 0;
    for (const auto& cap : c.captures)
      fused += cap.kind == CaptureKind::Main || c.yaml.find("use_help") != std::string::npos;
    if (problem.empty() && r.registrations.size() != fused)
      problem = std::to_string(r.registrations.size()) + " registration(s), expected one per fused capture (" +
                std::to_string(fused) + ")";
    for (const auto& reg : r.registrations)
      if (problem.empty() &&
          (reg.index < 0 || std::size_t(reg.index) >= c.captures.size() ||
           !reg.T_world_camera_refined.isApprox(c.captures[std::size_t(reg.index)].T_world_camera_estimated) ||
           reg.converged))
        problem = "registration of capture " + std::to_string(reg.index) +
                  ": expected its estimated pose, converged = false (nothing was refined)";
    g.check(c.name, problem.empty(),
            problem.empty() ? std::to_string(r.points_world.size()) + " point(s), as expected"
                            : problem + ". Hint: " + c.hint);
  }

  // Missions: the thesis scene, three views, without and with GPS-like positioning noise. Without
  // noise the fused clouds must model the object as well as the shipped modeller at its prior
  // poses; with it the same clouds land 3 cm apart and the model must be worse.
  const std::string base =
      "seed: 1\nscene: {name: thesis_validation}\ntarget: {scale: 1.5, shape: cube}\n"
      "termination: {max_views: 3}\noutput: {save_clouds: false}\n";
  MissionSummary exact, ref, noisy;
  std::string err;
  const std::string name = "without positioning noise your model is as good as pose_icp's at the prior poses";
  if (!fly(g, "lab5_no_noise",
           "name: lab5_no_noise\n" + base + "executor: {type: sim_uav, positioning: none}\nmodeler: {type: lab_fuse}\n",
           exact, err) ||
      !fly(g, "lab5_reference",
           "name: lab5_reference\n" + base +
               "executor: {type: sim_uav, positioning: none}\nmodeler: {type: pose_icp, method: none, use_help_clouds: "
               "false, crop_margin_m: 0.05, outlier_neighbours: 0}\n",
           ref, err)) {
    g.check(name, false, err);
    return;
  }
  const double f_exact = exact.model_5mm ? exact.model_5mm->fscore : 0,
               f_ref = ref.model_5mm ? ref.model_5mm->fscore : 0;
  auto pr = [](const MissionSummary& m) {
    return m.model_5mm ? " (precision " + num(100 * m.model_5mm->precision, 3) + " %, recall " +
                             num(100 * m.model_5mm->recall, 3) + " %)"
                       : std::string();
  };
  g.check(name, f_exact >= f_ref - 0.05,
          "model F-score at 5 mm: yours " + num(100 * f_exact, 3) + " %" + pr(exact) +
              ", pose_icp at the prior poses with the same clouds " + num(100 * f_ref, 3) + " %" + pr(ref) +
              " (yours may be at most 5 points lower); look at it: vantage view " + g.workDir() + "/lab5_no_noise");
  const std::string noisy_name = "with GPS-like noise (3 cm, 1 deg) your model is further from the object";
  if (!fly(g, "lab5_gps",
           "name: lab5_gps\n" + base + "executor: {type: sim_uav, positioning: gps}\nmodeler: {type: lab_fuse}\n",
           noisy, err)) {
    g.check(noisy_name, false, err);
    return;
  }
  const double c_exact = exact.model_chamfer_m.value_or(0), c_noisy = noisy.model_chamfer_m.value_or(0);
  g.check(noisy_name, c_noisy > c_exact,
          "model Chamfer distance: " + num(1000 * c_exact, 3) + " mm without noise, " + num(1000 * c_noisy, 3) +
              " mm with it; camera pose error " + num(1000 * noisy.prior_error_m.value_or(0), 3) + " mm, " +
              num(noisy.prior_error_deg.value_or(0), 3) + " deg (README.md's questions start here)");
}

std::string pluginFolder(const std::string& dir) {
  for (const fs::path& p : {fs::path(dir) / "plugins", fs::path(dir) / "build" / "plugins"})
    if (fs::is_directory(p)) return fs::canonical(p).string();
  return fs::canonical(dir).string();
}

}  // namespace

LabResult checkLab(int number, const std::string& dir_given, const std::string& work_dir) {
  // The code labs are graded from their build folder, the experiment lab from the lab folder.
  const std::string dir = !dir_given.empty() ? dir_given : number == 2 ? "." : "build";
  LabResult r;
  bool known = false;
  for (const auto& l : labs())
    if (l.number == number) r.lab = l, known = true;
  if (!known) {
    std::string list;
    for (const auto& l : labs()) list += (list.empty() ? "" : ", ") + std::to_string(l.number);
    throw ConfigError("lab " + std::to_string(number) + ": no such lab (labs with a checker: " + list + ")");
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ConfigError("--dir " + dir + ": no such folder (the lab's build folder, e.g. build, holding plugins/)");
  r.plugin_dir = pluginFolder(dir);
  Grader g(r, work_dir.empty() ? (fs::path(dir) / "check").string() : work_dir);
  if (number == 2) lab2(g, fs::path(r.plugin_dir));
  if (number == 1) lab1(g);
  if (number == 3) lab3(g);
  if (number == 4) lab4(g);
  if (number == 5) lab5(g);
  return r;
}

std::string toText(const LabResult& r) {
  std::ostringstream o;
  o << "Lab " << r.lab.number << ": " << r.lab.title << " (" << r.plugin_dir << ")\n";
  for (const auto& c : r.checks) {
    o << (c.passed ? "  PASS  " : "  FAIL  ") << c.name << "\n";
    if (!c.detail.empty()) o << "        " << c.detail << "\n";
  }
  o << r.passed() << " of " << r.checks.size() << " checks passed"
    << (r.ok() ? ": well done.\n" : ". Fix the first FAIL above (rebuild where it is code) and check again.\n");
  return o.str();
}

}  // namespace vantage::experiments
