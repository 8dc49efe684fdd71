// `vantage view`: the page is written from a real run, opens from disk with no network, and in
// headless Chromium (Debian's, software WebGL) it draws, counts what the run wrote, shows the map
// each step was scored on, and a picked or hovered view shows its row of views.csv. The live
// page (`vantage run --view`) follows a mission over HTTP; `vantage view --serve` serves a run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
std::pair<std::string, int> run(const std::string& cmd) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  return {out, ::pclose(p)};
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Chromium as the project runs it: headless, software WebGL, no background network (this
// machine's network is closed), a fresh profile. `extra` adds --dump-dom or --screenshot. Virtual
// time runs the page's timers at once and waits for pending requests; without it the page's own
// timings are real ones.
std::string chromium(const std::string& url, const std::string& profile, const std::string& extra,
                     bool virtual_time = true) {
  return "timeout 120 chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader "
         "--enable-unsafe-swiftshader "
         "--disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync "
         "--user-data-dir=" +
         profile + " --window-size=1280,800 " + (virtual_time ? "--virtual-time-budget=20000 " : "") + extra + " '" +
         url + "'";
}

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("id=\"vantage-status\"[^>]*" + name + "=\"([^\"]*)\""))) return "";
  return m[1];
}

// The page records console errors (and uncaught ones) in data-errors; present and empty = none.
bool noConsoleErrors(const std::string& dom) {
  return std::regex_search(dom, std::regex("id=\"vantage-status\"[^>]*data-errors=\"\""));
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> f;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  return f;
}

// A column of iterations.csv by its header name, one value per step.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  const auto rows = lines(csv);
  const auto head = fields(rows.at(0));
  const std::size_t c = std::size_t(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<std::string> out;
  for (std::size_t i = 1; i < rows.size(); ++i) out.push_back(fields(rows[i]).at(c));
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A program started in the background, its output in `log`; the test waits on its log, not on time.
pid_t spawn(const std::string& command, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command + " > '" + log + "' 2>&1").c_str(), (char*)nullptr);
    ::_exit(127);
  }
  return pid;
}

bool waitFor(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

// The exit status of a spawned program, or -1 when it has not ended within `seconds`.
int waitExit(pid_t pid, double seconds) {
  int status = 0;
  if (!waitFor([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, seconds)) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The URL a `vantage run --view` / `view --serve` log names, once it does.
std::string urlIn(const std::string& log) {
  std::smatch m;
  const std::string text = slurp(log);
  return std::regex_search(text, m, std::regex("(http://127\\.0\\.0\\.1:[0-9]+/)")) ? std::string(m[1]) : "";
}
}  // namespace

TEST(Viewer, APageOfARunDrawsItsViewsAndShowsAPickedViewsRow) {
  const std::string dir = vantage::test::tempDir("viewer");
  const std::string cli = VANTAGE_CLI;
  auto [out, rc] = run(cli + " --log-level warn run " + vantage::test::sourcePath("configs/thesis.yaml") + " --out " +
                       dir + "/run --set termination.max_views=2");
  ASSERT_EQ(rc, 0) << out;
  std::tie(out, rc) = run(cli + " view " + dir + "/run");
  ASSERT_EQ(rc, 0) << out;
  const std::string page = dir + "/run/view.html";
  ASSERT_TRUE(fs::exists(page));
  std::ifstream in(page);
  std::stringstream text;
  text << in.rdbuf();
  // Self-contained: nothing is loaded from a network (three.js is inlined as data: URLs).
  for (const char* remote : {"src=\"http", "href=\"http", "import \"http", "from 'http"})
    EXPECT_EQ(text.str().find(remote), std::string::npos) << remote;

  const std::vector<std::string> rows = lines(dir + "/run/views.csv");
  ASSERT_GT(rows.size(), 40u);
  if (::system("command -v chromium > /dev/null") != 0)
    FAIL() << "chromium is missing: scripts/setup installs it (scripts/debian-packages.txt)";
  const std::size_t pick = 7;
  std::tie(out, rc) =
      run(chromium("file://" + page + "#selftest=" + std::to_string(pick), dir + "/profile", "--dump-dom"));
  ASSERT_EQ(rc, 0) << out.substr(0, 2000);
  ASSERT_EQ(attribute(out, "data-ready"), "1") << out.substr(0, 4000);
  EXPECT_TRUE(noConsoleErrors(out)) << attribute(out, "data-errors");
  EXPECT_EQ(attribute(out, "data-views"), std::to_string(rows.size() - 1)) << "every row of views.csv";
  EXPECT_EQ(attribute(out, "data-iterations"), "2");
  EXPECT_GT(std::stoi(attribute(out, "data-drawn")), 8) << "of 64 sampled pixels, these are not background";
  // Step 0's views are shown first: as many as views.csv has for iteration 0.
  std::size_t step0 = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) step0 += rows[i].rfind("0,", 0) == 0;
  EXPECT_EQ(attribute(out, "data-shown-views"), std::to_string(step0));
  // The picked view's description carries its row: iteration,x,y,z,yaw,tilt,score,kind,seed.
  const std::string shown = attribute(out, "data-pick");
  std::vector<std::string> f;
  std::stringstream ss(rows[pick + 1]);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  ASSERT_EQ(f.size(), 9u);
  char xyz[128];
  std::snprintf(xyz, sizeof xyz, "x %.4f  y %.4f  z %.4f", std::stod(f[1]), std::stod(f[2]), std::stod(f[3]));
  EXPECT_NE(shown.find(xyz), std::string::npos) << shown << " / " << rows[pick + 1];
  EXPECT_NE(shown.find("iteration " + f[0]), std::string::npos) << shown;
  EXPECT_NE(shown.find("kind " + f[7]), std::string::npos) << shown;
  char score[64];
  std::snprintf(score, sizeof score, "score %.7g", std::stod(f[6]));
  EXPECT_NE(shown.find(std::string(score).substr(0, 10)), std::string::npos) << shown << " / " << score;

  // The map each step was scored on: its unknown cells are iterations.csv's unknown_before
  // (replayed from the saved clouds); at step 0, the start map.
  const auto before = column(dir + "/run/iterations.csv", "unknown_before");
  EXPECT_EQ(attribute(out, "data-snapshot"), "0");
  EXPECT_EQ(attribute(out, "data-shown-unknown"), before.at(0));
  EXPECT_EQ(attribute(out, "data-glyph"), "cone");
  // The side panel's pose rows are summary.json's, in millimetres and degrees.
  std::ifstream js(dir + "/run/summary.json");
  const auto e = nlohmann::json::parse(js)["pose_error"];
  char pose[160], points[160];
  std::snprintf(pose, sizeof pose, "<td>pose error</td><td>%.1f mm / %.2f° → %.1f mm / %.2f°</td>",
                1000 * e["prior_m"].get<double>(), e["prior_deg"].get<double>(), 1000 * e["refined_m"].get<double>(),
                e["refined_deg"].get<double>());
  std::snprintf(points, sizeof points, "<td>points' error</td><td>%.1f mm → %.1f mm</td>",
                1000 * e["prior_points_m"].get<double>(), 1000 * e["refined_points_m"].get<double>());
  EXPECT_NE(out.find(pose), std::string::npos) << pose;
  EXPECT_NE(out.find(points), std::string::npos) << points;

  // The slider moved to step 1 (an input event, as a hand moves it): step 1's views and the map
  // after step 0's captures; a pointer over the view step 1 flew to shows that view's row.
  std::tie(out, rc) = run(chromium("file://" + page + "#hovertest=1", dir + "/profile3", "--dump-dom"));
  ASSERT_EQ(rc, 0) << out.substr(0, 2000);
  ASSERT_EQ(attribute(out, "data-ready"), "1") << out.substr(0, 4000);
  EXPECT_TRUE(noConsoleErrors(out)) << attribute(out, "data-errors");
  EXPECT_EQ(attribute(out, "data-iteration"), "1");
  std::size_t step1 = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) step1 += rows[i].rfind("1,", 0) == 0;
  EXPECT_EQ(attribute(out, "data-shown-views"), std::to_string(step1));
  EXPECT_EQ(attribute(out, "data-snapshot"), "1");
  EXPECT_EQ(attribute(out, "data-shown-unknown"), before.at(1));
  EXPECT_GT(std::stoi(attribute(out, "data-shown-occupied")), 0) << "step 0's capture saw the object";
  const std::string hovered = attribute(out, "data-hovered");
  ASSERT_FALSE(hovered.empty()) << "the pointer found no view";
  EXPECT_EQ(hovered, attribute(out, "data-chosen-index"));
  const auto row = fields(rows.at(std::stoul(hovered) + 1));
  const auto cx = column(dir + "/run/iterations.csv", "x"), cy = column(dir + "/run/iterations.csv", "y");
  EXPECT_NEAR(std::stod(row.at(1)), std::stod(cx.at(1)), 1e-4) << "the hovered view is the one step 1 chose";
  EXPECT_NEAR(std::stod(row.at(2)), std::stod(cy.at(1)), 1e-4);
  // Highlighted: step 1's initial views (the circle) and the one its chosen view grew from.
  std::size_t initial1 = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    initial1 += rows[i].rfind("1,", 0) == 0 && fields(rows[i]).at(7) == "initial";
  EXPECT_EQ(attribute(out, "data-initial-views"), std::to_string(initial1));
  ASSERT_NE(attribute(out, "data-seed-view"), "-1") << "no seed view highlighted";
  const auto seed = fields(rows.at(std::stoul(attribute(out, "data-seed-view")) + 1));
  EXPECT_EQ(seed.at(0), "1");
  EXPECT_EQ(seed.at(7), "initial");
  EXPECT_EQ(seed.at(8), column(dir + "/run/iterations.csv", "seed_index").at(1));
  EXPECT_EQ(attribute(out, "data-captures"), std::to_string(lines(dir + "/run/clouds/poses.csv").size() - 1));
  const std::string tip = attribute(out, "data-hover");
  std::snprintf(xyz, sizeof xyz, "x %.4f  y %.4f  z %.4f", std::stod(row[1]), std::stod(row[2]), std::stod(row[3]));
  EXPECT_NE(tip.find(xyz), std::string::npos) << tip;
  EXPECT_NE(tip.find("iteration 1  kind " + row[7]), std::string::npos) << tip;

  // A screenshot for the docs (build tree; docs/viewer.md shows a copy).
  const std::string shot = dir + "/view.png";
  std::tie(out, rc) = run(chromium("file://" + page, dir + "/profile2", "--screenshot=" + shot));
  EXPECT_EQ(rc, 0) << out.substr(0, 2000);
  EXPECT_GT(fs::file_size(shot), 20000u);
}

TEST(Viewer, AFolderThatIsNotARunIsRefusedWithItsName) {
  const std::string dir = vantage::test::tempDir("viewer_empty");
  const auto [out, rc] = run(std::string(VANTAGE_CLI) + " view " + dir);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find(dir), std::string::npos) << out;
  EXPECT_NE(out.find("not a run folder"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/view.html"));
}

// `vantage report DIR --html`: one page with the sweep's table and curves, each run's view
// linked (and written); in Chromium a hovered point shows its row of curves.csv, and hiding a
// group removes its points.
TEST(Viewer, ASweepReportPageShowsItsTableCurvesAndRunLinks) {
  const std::string dir = vantage::test::tempDir("report_html");
  const std::string cli = VANTAGE_CLI;
  std::ofstream(dir + "/sweep.yaml") << "name: html\nbase: " << vantage::test::sourcePath("configs/thesis.yaml")
                                     << "\nset:\n  termination.max_views: 2\n  output.save_clouds: false\n"
                                        "  modeler.use_help_clouds: false\nseeds: [1, 2]\n"
                                        "axes:\n  scorer.type: [gaussian, unobserved_voxel]\n";
  auto [out, rc] = run(cli + " --log-level warn sweep " + dir + "/sweep.yaml --out " + dir + "/sweep --jobs 2 --quiet");
  ASSERT_EQ(rc, 0) << out;
  std::tie(out, rc) = run(cli + " --log-level warn report " + dir + "/sweep --html --no-plots");
  ASSERT_EQ(rc, 0) << out;
  const std::string page = dir + "/sweep/report/report.html";
  ASSERT_TRUE(fs::exists(page));
  std::ifstream in(page);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* remote : {"src=\"http", "href=\"http", "import \"http"})
    EXPECT_EQ(text.str().find(remote), std::string::npos) << remote;
  std::size_t views = 0;
  for (const auto& e : fs::directory_iterator(dir + "/sweep/runs")) views += fs::exists(e.path() / "view.html");
  EXPECT_EQ(views, 4u) << "every run's view.html is written for the links";

  // g1 (unobserved_voxel) after its 2nd view, as report/curves.csv has it.
  double mean = -1, sd = -1;
  int runs = 0;
  for (const auto& l : lines(dir + "/sweep/report/curves.csv")) {
    if (l.rfind("g1,2,", 0) == 0) {
      ASSERT_EQ(std::sscanf(l.c_str(), "g1,2,%lf,%lf,%*f,%*f,%*f,%d", &mean, &sd, &runs), 3);
    }
  }
  ASSERT_EQ(runs, 2) << "curves.csv has no row g1, view 2";

  if (::system("command -v chromium > /dev/null") != 0)
    FAIL() << "chromium is missing: scripts/setup installs it (scripts/debian-packages.txt)";
  std::tie(out, rc) = run(chromium("file://" + page + "#selftest=1,2", dir + "/profile", "--dump-dom"));
  ASSERT_EQ(rc, 0) << out.substr(0, 2000);
  ASSERT_EQ(attribute(out, "data-ready"), "1") << out.substr(0, 4000);
  EXPECT_EQ(attribute(out, "data-groups"), "2");
  EXPECT_EQ(attribute(out, "data-rows"), "2") << "one table row per group";
  EXPECT_EQ(attribute(out, "data-links"), "4") << "one link per run";
  EXPECT_EQ(attribute(out, "data-points-initial"), "8") << "2 groups x 2 views x 2 plots";
  EXPECT_EQ(attribute(out, "data-points-after-hide"), "4") << "g0 hidden";
  const std::string tip = attribute(out, "data-tip");
  ASSERT_NE(tip.find("g1"), std::string::npos) << tip;
  ASSERT_NE(tip.find("view 2"), std::string::npos) << tip;
  double shown_mean = 0, shown_sd = 0;
  int shown_runs = 0;
  const std::size_t at = tip.find("unknown cells ");
  ASSERT_NE(at, std::string::npos) << tip;
  ASSERT_EQ(std::sscanf(tip.c_str() + at, "unknown cells %lf ± %lf (%d runs)", &shown_mean, &shown_sd, &shown_runs), 3)
      << tip;
  EXPECT_NEAR(shown_mean, mean, 0.5 + 5e-4 * mean) << tip;
  EXPECT_NEAR(shown_sd, sd, 0.5 + 5e-4 * sd) << tip;
  EXPECT_EQ(shown_runs, 2);

  const std::string shot = dir + "/report.png";
  std::tie(out, rc) = run(chromium("file://" + page, dir + "/profile2", "--screenshot=" + shot));
  EXPECT_EQ(rc, 0) << out.substr(0, 2000);
  EXPECT_GT(fs::file_size(shot), 20000u);
}

// The exhaustive grid's 65,856 views of one step (plus the 24 initial ones) all drawn — as
// points with a line along each axis, the page's choice above 4,000 — and the view the step flew
// to found under the pointer among them. Load and frame times are printed (docs/viewer.md).
TEST(Viewer, AnExhaustiveStepShowsEveryViewAndTheChosenOneUnderThePointer) {
  const std::string dir = vantage::test::tempDir("viewer_exhaustive");
  const std::string cli = VANTAGE_CLI;
  auto [out, rc] = run(cli + " --log-level warn run " + vantage::test::sourcePath("configs/thesis_exhaustive.yaml") +
                       " --out " + dir + "/run --set termination.max_views=1 --set output.save_views=true");
  ASSERT_EQ(rc, 0) << out;
  std::tie(out, rc) = run(cli + " view " + dir + "/run");
  ASSERT_EQ(rc, 0) << out;
  const std::vector<std::string> rows = lines(dir + "/run/views.csv");
  ASSERT_EQ(rows.size(), 1u + 24 + 65856);
  if (::system("command -v chromium > /dev/null") != 0)
    FAIL() << "chromium is missing: scripts/setup installs it (scripts/debian-packages.txt)";
  std::tie(out, rc) = run(chromium("file://" + dir + "/run/view.html#hovertest=0", dir + "/profile", "--dump-dom"));
  ASSERT_EQ(rc, 0) << out.substr(0, 2000);
  ASSERT_EQ(attribute(out, "data-ready"), "1") << out.substr(0, 4000);
  EXPECT_TRUE(noConsoleErrors(out)) << attribute(out, "data-errors");
  EXPECT_EQ(attribute(out, "data-shown-views"), std::to_string(rows.size() - 1));
  EXPECT_EQ(attribute(out, "data-glyph"), "line");
  const std::string hovered = attribute(out, "data-hovered");
  ASSERT_FALSE(hovered.empty()) << "the pointer found no view";
  EXPECT_EQ(hovered, attribute(out, "data-chosen-index"));
  const auto row = fields(rows.at(std::stoul(hovered) + 1));
  const auto score = column(dir + "/run/iterations.csv", "chosen_score");
  EXPECT_NEAR(std::stod(row.at(6)), std::stod(score.at(0)), 1e-3 * std::stod(score.at(0)));
  // Real time, not virtual: what a user waits for (SwiftShader, this machine's two cores).
  std::tie(out, rc) = run(chromium("file://" + dir + "/run/view.html", dir + "/profile2", "--dump-dom", false));
  std::printf("exhaustive step: page loaded and first frame drawn in %s ms, a frame %s ms\n",
              attribute(out, "data-load-ms").c_str(), attribute(out, "data-frame-ms").c_str());
  // For the docs (docs/images/viewer_exhaustive.png is a copy).
  const std::string shot = dir + "/exhaustive.png";
  std::tie(out, rc) = run(chromium("file://" + dir + "/run/view.html", dir + "/profile3", "--screenshot=" + shot));
  EXPECT_EQ(rc, 0) << out.substr(0, 2000);
  EXPECT_GT(fs::file_size(shot), 20000u);
}

// `vantage run --view`: the page served while the mission flies redraws in place as steps end,
// and stays served after it; a busy port is a clear error; `vantage view --serve` serves a run.
// The mission's scorer waits (a Python gain, up to 60 s) until the test has seen the page sent,
// so the page is open before the first step has flown.
TEST(Viewer, TheLivePageFollowsTheMissionAndStaysServedAfterIt) {
  if (::system("command -v chromium > /dev/null") != 0)
    FAIL() << "chromium is missing: scripts/setup installs it (scripts/debian-packages.txt)";
  const std::string dir = vantage::test::tempDir("viewer_live");
  const std::string cli = VANTAGE_CLI;
  std::ofstream(dir + "/gate.py") << "import os, time\nimport numpy as np\n\n"
                                     "def score(p, view, ray, n_views):\n"
                                     "    t0 = time.monotonic()\n"
                                     "    while os.path.exists('"
                                  << dir
                                  << "/hold') and time.monotonic() - t0 < 60:\n"
                                     "        time.sleep(0.02)\n"
                                     "    return np.bincount(view, weights=(p == 0.5).astype(np.float64), "
                                     "minlength=n_views)\n";
  std::ofstream(dir + "/live.yaml") << "name: live\nseed: 1\nscene: {name: thesis_validation}\n"
                                       "termination: {max_views: 2}\nscorer: {type: python, module: gate, path: '"
                                    << dir << "'}\nmodeler: {type: pose_icp, method: none}\n";
  std::ofstream(dir + "/hold") << "";
  const std::string log = dir + "/vantage.log";
  const pid_t vantage =
      spawn(cli + " run " + dir + "/live.yaml --out " + dir + "/run --view --port 0 --bind 127.0.0.1", log);
  ASSERT_TRUE(waitFor([&] { return !urlIn(log).empty(); }, 60)) << slurp(log);
  const std::string url = urlIn(log);

  // Chromium keeps the page open while its long poll is pending (virtual time waits for it).
  const pid_t browser = spawn(chromium(url, dir + "/profile", "--dump-dom"), dir + "/dom.html");
  ASSERT_TRUE(waitFor([&] { return slurp(log).find("page sent to") != std::string::npos; }, 60)) << slurp(log);
  fs::remove(dir + "/hold");
  ASSERT_EQ(waitExit(browser, 150), 0) << slurp(dir + "/dom.html").substr(0, 2000);
  const std::string dom = slurp(dir + "/dom.html");
  ASSERT_EQ(attribute(dom, "data-ready"), "1") << dom.substr(0, 4000);
  EXPECT_TRUE(noConsoleErrors(dom)) << attribute(dom, "data-errors");
  EXPECT_EQ(attribute(dom, "data-live-done"), "1") << slurp(log);
  const std::string seen = attribute(dom, "data-live-seen");
  EXPECT_EQ(seen.substr(0, 2), "0,") << seen << ": the page opened before the first step";
  EXPECT_EQ(seen.substr(seen.size() - 2), ",2") << seen << ": and redrew with both steps";
  EXPECT_EQ(attribute(dom, "data-iterations"), "2");
  EXPECT_EQ(attribute(dom, "data-views"), std::to_string(lines(dir + "/run/views.csv").size() - 1));
  EXPECT_EQ(attribute(dom, "data-captures"), std::to_string(lines(dir + "/run/clouds/poses.csv").size() - 1));
  EXPECT_EQ(attribute(dom, "data-iteration"), "1") << "the page follows the newest step";

  // Still served: a second server on its port is refused, naming it; then Ctrl-C ends it.
  ASSERT_TRUE(waitFor([&] { return slurp(log).find("until Ctrl-C") != std::string::npos; }, 60)) << slurp(log);
  const std::string port = url.substr(url.rfind(':') + 1, url.size() - url.rfind(':') - 2);
  auto [out, rc] = run("timeout 60 " + cli + " view --serve " + dir + "/run --port " + port);
  EXPECT_EQ(WEXITSTATUS(rc), 2) << out;
  EXPECT_NE(out.find("cannot listen on 127.0.0.1:" + port), std::string::npos) << out;
  ::kill(vantage, SIGINT);
  EXPECT_EQ(waitExit(vantage, 30), 0) << slurp(log);
  EXPECT_TRUE(fs::exists(dir + "/run/view.html")) << "the run's page is written when the mission ends";

  // `vantage view --serve`: the finished run, served until Ctrl-C.
  const pid_t server = spawn(cli + " view --serve " + dir + "/run --port 0", dir + "/serve.log");
  ASSERT_TRUE(waitFor([&] { return !urlIn(dir + "/serve.log").empty(); }, 60)) << slurp(dir + "/serve.log");
  std::tie(out, rc) = run(chromium(urlIn(dir + "/serve.log"), dir + "/profile2", "--dump-dom"));
  ASSERT_EQ(rc, 0) << out.substr(0, 2000);
  EXPECT_EQ(attribute(out, "data-ready"), "1") << out.substr(0, 4000);
  EXPECT_TRUE(noConsoleErrors(out)) << attribute(out, "data-errors");
  EXPECT_EQ(attribute(out, "data-live-done"), "1");
  EXPECT_EQ(attribute(out, "data-iterations"), "2");
  ::kill(server, SIGINT);
  EXPECT_EQ(waitExit(server, 30), 0) << slurp(dir + "/serve.log");
}
