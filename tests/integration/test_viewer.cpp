// `vantage view`: the page is written from a real run, opens from disk with no network, and in
// headless Chromium (Debian's, software WebGL) it draws, counts what the run wrote, and a picked
// view shows its row of views.csv.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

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
// machine's network is closed), a fresh profile. `extra` adds --dump-dom or --screenshot.
std::string chromium(const std::string& url, const std::string& profile, const std::string& extra) {
  return "timeout 120 chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader "
         "--enable-unsafe-swiftshader "
         "--disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync "
         "--user-data-dir=" +
         profile + " --window-size=1280,800 --virtual-time-budget=20000 " + extra + " '" + url + "'";
}

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("id=\"vantage-status\"[^>]*" + name + "=\"([^\"]*)\""))) return "";
  return m[1];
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
