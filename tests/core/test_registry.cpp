#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
std::string caseDir(const std::string& c) { return std::string(VANTAGE_TEST_PLUGIN_ROOT) + "/" + c; }

// What the registry reports about the libraries it skipped, one line each.
std::string problemsOf(const std::vector<std::string>& dirs) {
  PluginRegistry r(dirs);
  std::string out;
  for (const auto& p : r.problems()) out += p.library + ": " + p.error + "\n";
  return out;
}
}  // namespace

TEST(Registry, LoadsAGoodPluginWithItsSchema) {
  PluginRegistry r({caseDir("good")});
  const PluginInfo& info = r.find(Role::Scorer, "test_constant");
  EXPECT_EQ(info.summary, "test: constant score");
  ASSERT_NE(info.schema.find("value"), nullptr);
  EXPECT_EQ(info.schema.find("value")->constraint(), "in [0, 100]");
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  const PluginFactory make(r, ctx);
  auto scorer = make.scorer(make.config(Role::Scorer, "test_constant", "{value: 4.5}"), "scorer.custom");
  EXPECT_DOUBLE_EQ(scorer->score(View()), 4.5);
  EXPECT_EQ(scorer->type(), "test_constant");
  EXPECT_EQ(scorer->name(), "scorer.custom");
}

TEST(Registry, ObjectsKeepTheirLibraryLoaded) {
  std::shared_ptr<Scorer> scorer;
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  {
    PluginRegistry r({caseDir("good")});
    const PluginFactory make(r, ctx);
    scorer = make.scorer(make.config(Role::Scorer, "test_constant", "{value: 2}"));
  }  // the registry is gone; the object's deleter still holds the library
  EXPECT_DOUBLE_EQ(scorer->score(View()), 2.0);
}

TEST(Registry, UnknownNameListsTheAvailableOnes) {
  PluginRegistry r({caseDir("good")});
  try {
    r.find(Role::Scorer, "nope");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_STREQ(e.what(), "unknown scorer 'nope'; available: test_constant");
  }
  EXPECT_THROW(r.find(Role::Optimizer, "test_constant"), PluginError);
}

TEST(Registry, DuplicateNameNamesBothLibrariesAndIsNotUsable) {
  const std::string msg = problemsOf({caseDir("duplicate")});
  EXPECT_NE(msg.find("duplicate scorer 'test_constant': defined in '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vantage_scorer_test_constant_again.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vantage_scorer_test_constant_copy.so"), std::string::npos) << msg;
  PluginRegistry r({caseDir("duplicate")});
  EXPECT_EQ(r.tryFind(Role::Scorer, "test_constant"), nullptr) << "ambiguous: neither copy is used";
  try {
    r.find(Role::Scorer, "test_constant");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate scorer 'test_constant'"), std::string::npos) << e.what();
  }
}

TEST(Registry, LibraryWithoutTheSymbolIsReportedAndSkipped) {
  const std::string msg = problemsOf({caseDir("nosymbol")});
  EXPECT_NE(msg.find("vantage_test_nosymbol.so: exports no Vantage plugin"), std::string::npos) << msg;
}

TEST(Registry, LibraryBuiltForAnotherCoreIsReportedAndSkipped) {
  const std::string msg = problemsOf({caseDir("wrong_abi")});
  EXPECT_NE(msg.find("was built against Vantage plugin ABI 999"), std::string::npos) << msg;
  PluginRegistry r({caseDir("wrong_abi")});
  EXPECT_TRUE(r.plugins().empty());
}

// A broken library beside good ones costs only itself: the others load and run.
TEST(Registry, ABrokenLibraryDoesNotStopTheOthers) {
  const std::string dir = test::tempDir("registry_broken");
  std::filesystem::copy_file(caseDir("good") + "/vantage_scorer_test_constant.so",
                             dir + "/vantage_scorer_test_constant.so");
  {
    std::ofstream junk(dir + "/vantage_scorer_junk.so", std::ios::binary);
    junk << "\x7f"
         << "ELF this is not a shared library";
  }
  PluginRegistry r({dir});
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_NE(r.problems()[0].library.find("vantage_scorer_junk.so"), std::string::npos);
  EXPECT_NE(r.tryFind(Role::Scorer, "test_constant"), nullptr);
  try {
    r.find(Role::Scorer, "junk");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("vantage_scorer_junk.so' was skipped"), std::string::npos) << e.what();
  }
}

TEST(Registry, ThrowingConfigureNamesThePlugin) {
  PluginRegistry r({caseDir("throws")});
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  const PluginFactory make(r, ctx);
  try {
    make.scorer(make.config(Role::Scorer, "test_throws"));
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_STREQ(e.what(), "scorer 'test_throws' failed to configure: calibration file missing");
  }
}

TEST(Registry, MissingDirectoriesAreIgnoredAndSearchPathHonoursTheEnvironment) {
  PluginRegistry r({"/nonexistent/dir", caseDir("good"), caseDir("good")});
  EXPECT_EQ(r.plugins().size(), 1u);  // the same folder twice is scanned once
  ::setenv("VANTAGE_PLUGIN_PATH", (caseDir("good") + ":/x").c_str(), 1);
  const auto path = PluginRegistry::defaultSearchPath();
  ::unsetenv("VANTAGE_PLUGIN_PATH");
  EXPECT_EQ(path.back(), "/x");
  EXPECT_EQ(path[path.size() - 2], caseDir("good"));
}

TEST(Registry, RolesAreConfiguredAfterWhatTheyNeed) {
  const std::vector<Role> order = configureOrder();
  ASSERT_EQ(order.size(), std::size_t(kRoleCount));
  auto pos = [&](Role r) { return std::find(order.begin(), order.end(), r) - order.begin(); };
  for (Role r : order)
    for (Role d : roleDependencies(r)) EXPECT_LT(pos(d), pos(r)) << toString(d) << " before " << toString(r);
  EXPECT_LT(pos(Role::Scorer), pos(Role::Optimizer));
  EXPECT_LT(pos(Role::Executor), pos(Role::Scorer)) << "scorers read the executor's pose error model";
}

TEST(Registry, TheBuildShipsEveryThesisPlugin) {
  const PluginRegistry& r = test::registry();
  for (Role role : {Role::Initializer, Role::Scorer, Role::Optimizer, Role::PathPlanner, Role::CollisionChecker,
                    Role::Executor, Role::Modeler})
    EXPECT_NE(r.tryFind(role, defaultPluginType(role)), nullptr) << toString(role);
  EXPECT_NE(r.tryFind(Role::Optimizer, "exhaustive_grid"), nullptr);
}
