#include <gtest/gtest.h>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
std::string caseDir(const std::string& c) { return std::string(VANTAGE_TEST_PLUGIN_ROOT) + "/" + c; }

std::string errorOf(const std::vector<std::string>& dirs) {
  try {
    PluginRegistry r(dirs);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Registry, LoadsAGoodPluginWithItsSchema) {
  PluginRegistry r({caseDir("good")});
  const PluginInfo& info = r.find(Role::Scorer, "test_constant");
  EXPECT_EQ(info.summary, "test: constant score");
  ASSERT_NE(info.schema.find("value"), nullptr);
  EXPECT_EQ(info.schema.find("value")->constraint(), "in [0, 100]");
  auto scorer = r.create<Scorer>(Role::Scorer, "test_constant");
  WorldModel map;
  MissionContext ctx = test::makeContext(map);
  ParamSet p(info.schema);
  p.set("value", 4.5);
  configurePlugin(*scorer, Role::Scorer, ctx, p);
  EXPECT_DOUBLE_EQ(scorer->score(View()), 4.5);
  EXPECT_EQ(scorer->typeName(), "test_constant");
}

TEST(Registry, ObjectsKeepTheirLibraryLoaded) {
  std::shared_ptr<Scorer> scorer;
  {
    PluginRegistry r({caseDir("good")});
    scorer = r.create<Scorer>(Role::Scorer, "test_constant");
  }  // the registry is gone; the object's deleter still holds the library
  WorldModel map;
  MissionContext ctx = test::makeContext(map);
  ParamSet p;
  p.set("value", 2.0);
  scorer->configure(ctx, p);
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

TEST(Registry, DuplicateNameNamesBothLibraries) {
  const std::string msg = errorOf({caseDir("duplicate")});
  EXPECT_NE(msg.find("duplicate scorer 'test_constant': defined in '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vantage_scorer_test_constant_again.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vantage_scorer_test_constant_copy.so"), std::string::npos) << msg;
}

TEST(Registry, LibraryWithoutTheSymbolIsAnError) {
  const std::string msg = errorOf({caseDir("nosymbol")});
  EXPECT_NE(msg.find("vantage_test_nosymbol.so' exports no Vantage plugin"), std::string::npos) << msg;
}

TEST(Registry, LibraryBuiltForAnotherCoreIsAnError) {
  const std::string msg = errorOf({caseDir("wrong_abi")});
  EXPECT_NE(msg.find("was built against Vantage plugin ABI 999"), std::string::npos) << msg;
}

TEST(Registry, ThrowingConfigureNamesThePlugin) {
  PluginRegistry r({caseDir("throws")});
  auto s = r.create<Scorer>(Role::Scorer, "test_throws");
  WorldModel map;
  MissionContext ctx = test::makeContext(map);
  try {
    configurePlugin(*s, Role::Scorer, ctx, ParamSet());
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

TEST(Registry, TheBuildShipsEveryThesisPlugin) {
  const PluginRegistry& r = test::registry();
  for (Role role : {Role::Initializer, Role::Scorer, Role::Optimizer, Role::PathPlanner, Role::CollisionChecker,
                    Role::Executor, Role::Modeler})
    EXPECT_NE(r.tryFind(role, defaultPluginType(role)), nullptr) << toString(role);
  EXPECT_NE(r.tryFind(Role::Optimizer, "exhaustive_grid"), nullptr);
}
