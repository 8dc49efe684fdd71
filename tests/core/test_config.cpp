#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/yaml_file.hpp"

using namespace vantage;

namespace {
std::string badFile(const std::string& name) { return std::string(VANTAGE_TEST_DATA_DIR) + "/bad_configs/" + name; }

std::string errorOf(const std::string& file, const std::vector<Override>& overrides = {}) {
  try {
    loadConfig(file, test::registry(), overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

struct BadConfig {
  const char* file;
  const char* location;  // file:line:column, or "" when the message has none
  const char* message;   // a fragment the message must contain
};

class BadConfigs : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigs, ReportFileLineKeyAndConstraint) {
  const BadConfig& c = GetParam();
  const std::string msg = errorOf(badFile(c.file));
  EXPECT_NE(msg.find(std::string(c.file) + c.location), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Messages, BadConfigs,
    ::testing::Values(
        BadConfig{"syntax_error.yaml", ":6:1", "YAML syntax error"},
        BadConfig{"unknown_plugin_key.yaml", ":5:3", "unknown key 'scorer.sigmaa'; did you mean 'sigma'?"},
        BadConfig{"unknown_top_key.yaml", ":2:1", "unknown key 'scorr'; did you mean 'scorer'?"},
        BadConfig{"unknown_plugin.yaml", ":2:9", "unknown scorer 'gaussain'; did you mean 'gaussian'?; available: "},
        BadConfig{"out_of_range.yaml", ":3:10", "scorer.sigma = -0.1. Violated constraint: in [0.0001, 10]"},
        BadConfig{"wrong_type_number.yaml", ":3:11", "optimizer.step_m = 'fast': expected a number"},
        BadConfig{"wrong_type_int.yaml", ":3:6", "initializer.n = '2.5': expected an integer"},
        BadConfig{"wrong_type_bool.yaml", ":2:13", "output.save_map = 'perhaps': expected a bool"},
        BadConfig{"wrong_vector.yaml", ":2:11", "target.center = a list: expected a list of 3 numbers"},
        BadConfig{"far_before_near.yaml", ":3:10",
                  "camera.far_m = 1, camera.near_m = 2. Violated constraint: far_m > near_m"},
        BadConfig{"prob_out_of_range.yaml", ":4:13", "map.prob_hit = 1.5. Violated constraint: in [0.5001, 0.9999]"},
        BadConfig{"unknown_scene.yaml", ":2:9",
                  "scene.name = moon. Violated constraint: one of {thesis_validation, cage, file, none}"},
        BadConfig{"bad_choice.yaml", ":3:16",
                  "executor.positioning = laser. Violated constraint: one of {gps, mocap, none, custom}"},
        BadConfig{"not_a_mapping.yaml", ":1:1", "the config must be a mapping"},
        BadConfig{"section_not_mapping.yaml", ":1:9", "camera = '42': expected a mapping of parameters"},
        BadConfig{"zero_views.yaml", ":2:14", "termination.max_views = 0. Violated constraint: in [1, 10000]"},
        BadConfig{"clamp_order.yaml", ":2:14",
                  "map.clamp_min = 0.5, map.clamp_max = 0.5. Violated constraint: clamp_min < clamp_max"},
        // Cross-field constraints declared by plugins and sections (checked by validate, run and sweeps).
        BadConfig{"view_sphere_elevations.yaml", ":3:22",
                  "initializer.min_elevation_deg = 50, initializer.max_elevation_deg = 40. Violated constraint: "
                  "min_elevation_deg < max_elevation_deg"},
        BadConfig{"random_shell_radii.yaml", ":3:17",
                  "initializer.min_radius_m = 2, initializer.max_radius_m = 1. Violated constraint: min_radius_m <= "
                  "max_radius_m"},
        BadConfig{"inverted_workspace.yaml", ":2:8",
                  "workspace.min = [1, 1, 1], workspace.max = [0, 2, 2]. Violated constraint: min < max on every axis"},
        BadConfig{
            "circle_impossible.yaml", ":2:14",
            "initializer.alpha_deg = 20, initializer.beta_deg = 15, initializer.tau_deg = 30.5. Violated constraint: a "
            "circle satisfies Eq. 4.1-4.2"},
        BadConfig{"ray_step_too_large.yaml", ":4:16",
                  "camera.ray_step_px = 10, camera.width = 8, camera.height = 8. Violated constraint: ray_step_px <= "
                  "min(width, height)"},
        BadConfig{"no_scene_no_workspace.yaml", ":2:3", "scene.name = none needs workspace.min and workspace.max"}),
    [](const ::testing::TestParamInfo<BadConfig>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(Config, MissingFileIsReported) {
  EXPECT_NE(errorOf("/nonexistent/vantage.yaml").find("/nonexistent/vantage.yaml: cannot open config file"),
            std::string::npos);
}

TEST(Config, DefaultsFillEveryRole) {
  const MissionConfig c = parseConfig("{}", "empty.yaml", test::registry());
  EXPECT_EQ(c.role(Role::Scorer).type, "gaussian");
  EXPECT_EQ(c.role(Role::Optimizer).type, "hill_climb");
  EXPECT_DOUBLE_EQ(c.role(Role::Scorer).params.getDouble("sigma"), 0.1);
  EXPECT_DOUBLE_EQ(c.section("map").getDouble("resolution_m"), 0.025);
  EXPECT_EQ(c.name, "empty");
  EXPECT_EQ(c.seed, 1u);
}

TEST(Config, OverridesApplyAndAreNamedInErrors) {
  const MissionConfig c = loadConfig(
      test::sourcePath("configs/thesis.yaml"), test::registry(),
      {parseOverride("scorer.sigma=0.2"), parseOverride("seed=9"), parseOverride("optimizer=exhaustive_grid")});
  EXPECT_DOUBLE_EQ(c.role(Role::Scorer).params.getDouble("sigma"), 0.2);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.role(Role::Optimizer).type, "exhaustive_grid");
  const std::string msg = errorOf(test::sourcePath("configs/thesis.yaml"), {parseOverride("scorer.sigma=-3")});
  EXPECT_NE(msg.find("--set scorer.sigma: scorer.sigma = -3. Violated constraint"), std::string::npos) << msg;
  EXPECT_THROW(parseOverride("scorer.sigma"), ConfigError);
}

TEST(Config, ResolvedConfigRoundTrips) {
  const MissionConfig a = loadConfig(test::sourcePath("configs/thesis.yaml"), test::registry());
  YAML::Emitter e;
  e << a.resolved();
  const MissionConfig b = parseConfig(e.c_str(), "resolved.yaml", test::registry());
  YAML::Emitter e2;
  e2 << b.resolved();
  EXPECT_EQ(std::string(e.c_str()), std::string(e2.c_str()));
  EXPECT_EQ(b.role(Role::Initializer).params.getInt("n"), 24);
}

// yaml-cpp 0.7 loops for ever on a ',' no rule takes (found by fuzz_config and fuzz_scene_file);
// each of these must be a syntax error at the comma, not a hang.
TEST(Config, ACommaTheParserCannotTakeIsASyntaxErrorAtTheComma) {
  struct Case {
    const char* text;
    const char* where;
  };
  for (const Case& c :
       {Case{",target\n", "t.yaml:1:1:"}, Case{"# a config\n  , - {a: 1}\n", "t.yaml:2:3:"},
        Case{"o# A b-ne # A scene file: a table with a b [0.8, 0.6, 0.75], posits{ceion:n [0, 0, 0]}\n , - "
             "{name: vase, shape: cylaw_d, 0.75], yaw_deg: 20, ta",
             "t.yaml:2:2:"}}) {
    std::string msg = "(no error)";
    try {
      parseYaml(c.text, "t.yaml");
    } catch (const ConfigError& e) {
      msg = e.what();
    }
    EXPECT_EQ(msg.rfind(c.where, 0), 0u) << c.text << " -> " << msg;
    EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  }
}

TEST(Config, ASecondDocumentIsNamedWithBothLines) {
  try {
    parseYaml("seed: 1\n---\nseed: 2\n", "t.yaml");
    FAIL() << "two documents were accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "t.yaml:2:1: a second YAML document ('---'); a file holds one (the first starts at line 1)");
  }
}

// The facade mission (experiments/facade, issue 13) is not in configs/, so the test that runs
// every shipped config does not load it: it must stay valid on its own.
TEST(Config, TheFacadeExperimentIsValid) {
  const MissionConfig c = loadConfig(test::sourcePath("experiments/facade/facade.yaml"), test::registry());
  EXPECT_EQ(c.name, "facade");
  EXPECT_DOUBLE_EQ(c.section("map").getDouble("resolution_m"), 0.05);
  EXPECT_EQ(c.role(Role::Modeler).params.getString("mesh"), "none");
  EXPECT_DOUBLE_EQ(c.role(Role::Modeler).params.getDouble("registration_voxel_m"), 0.05);
}
