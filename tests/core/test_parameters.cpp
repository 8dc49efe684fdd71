#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/parameters.hpp"

using namespace vantage;

namespace {
enum class Mode { A, B };

// A struct declaring its parameters the way plugins do.
struct Options {
  double step_m = 0.1;
  int n = 24;
  bool cache = true;
  Mode mode = Mode::A;
  std::optional<Eigen::Vector3d> center;
  double lo = 0.0, hi = 1.0;
  static void declareParameters(ParamBinder<Options>& p) {
    p.add("step_m", &Options::step_m, "step").range(0.001, 10).withUnit("m");
    p.add("n", &Options::n, "views").range(1, 100);
    p.add("cache", &Options::cache, "cache");
    p.choice("mode", &Options::mode, {{"a", Mode::A}, {"b", Mode::B}}, "mode");
    p.add("center", &Options::center, "centre");
    p.add("lo", &Options::lo, "lower");
    p.add("hi", &Options::hi, "upper");
    p.require(
        "lo < hi", [](const Options& o) { return o.lo < o.hi; }, &Options::lo, &Options::hi);
  }
};

struct Twice {
  double a = 0;
  static void declareParameters(ParamBinder<Twice>& p) {
    p.add("a", &Twice::a, "a");
    p.add("a", &Twice::a, "again");
  }
};

struct Undeclared {
  double a = 0, b = 0;
  static void declareParameters(ParamBinder<Undeclared>& p) {
    p.add("a", &Undeclared::a, "a");
    p.require(
        "a < b", [](const Undeclared& u) { return u.a < u.b; }, &Undeclared::a, &Undeclared::b);
  }
};

std::string errorOf(const ParamSchema& s, const std::string& yaml) {
  try {
    validateParams(s, YAML::Load(yaml), "opts.yaml", "opts");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Parameters, DefaultsComeFromTheMembersAndValuesGoBackIntoThem) {
  const ParamSchema s = schemaOf<Options>();
  const ParamSet d(s);
  EXPECT_DOUBLE_EQ(d.getDouble("step_m"), 0.1);
  EXPECT_EQ(d.getInt("n"), 24);
  EXPECT_DOUBLE_EQ(d.getDouble("n"), 24.0);  // ints convert to double
  EXPECT_TRUE(d.getBool("cache"));
  EXPECT_EQ(d.getString("mode"), "a");
  EXPECT_FALSE(d.has("center"));  // optional: unset unless given
  EXPECT_THROW(d.getVector3("center"), std::logic_error);
  EXPECT_THROW(d.getString("n"), std::logic_error);
  EXPECT_EQ(s.find("mode")->constraint(), "one of {a, b}");

  Options o;
  s.apply(&o,
          validateParams(s, YAML::Load("{step_m: 0.5, n: 3, cache: false, mode: b, center: [1, 2, 3]}"), "x", "opts"));
  EXPECT_DOUBLE_EQ(o.step_m, 0.5);
  EXPECT_EQ(o.n, 3);
  EXPECT_FALSE(o.cache);
  EXPECT_EQ(o.mode, Mode::B);
  ASSERT_TRUE(o.center);
  EXPECT_TRUE(o.center->isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(Parameters, ConstraintsAreChecked) {
  const ParamSchema s = schemaOf<Options>();
  const ParamSpec& d = *s.find("step_m");
  EXPECT_EQ(d.check(ParamValue(1.5)), "");
  EXPECT_EQ(d.check(ParamValue(12.5)), "in [0.001, 10]");
  EXPECT_EQ(d.check(ParamValue(-1LL)), "in [0.001, 10]");
  EXPECT_EQ(s.find("mode")->check(ParamValue(std::string("c"))), "one of {a, b}");
  EXPECT_EQ(formatValue(ParamValue(Eigen::Vector3d(1, 2.5, -3))), "[1, 2.5, -3]");
  EXPECT_EQ(formatValue(ParamValue(true)), "true");
  // An int member cannot hold what a long long can.
  EXPECT_NE(s.find("n")->check(ParamValue(10000000000LL)), "");
}

TEST(Parameters, CrossFieldConstraintsNameBothValuesAndTheLine) {
  const ParamSchema s = schemaOf<Options>();
  ASSERT_EQ(s.constraints().size(), 1u);
  EXPECT_EQ(s.constraints()[0].keys, (std::vector<std::string>{"lo", "hi"}));
  EXPECT_EQ(errorOf(s, "{lo: 0.5, hi: 0.9}"), "(no error)");
  EXPECT_EQ(errorOf(s, "{n: 2,\n hi: -1}"), "opts.yaml:2:6: opts.lo = 0, opts.hi = -1. Violated constraint: lo < hi");
  EXPECT_EQ(errorOf(s, "{lo: 2}"), "opts.yaml:1:6: opts.lo = 2, opts.hi = 1. Violated constraint: lo < hi");
  EXPECT_NE(markdownTable(s).find("Constraints: `lo < hi`"), std::string::npos);
}

TEST(Parameters, TyposInDeclarationsFailWhenTheSchemaIsBuilt) {
  EXPECT_THROW(schemaOf<Twice>(), std::logic_error);
  EXPECT_THROW(schemaOf<Undeclared>(), std::logic_error);
}
