#include <gtest/gtest.h>

#include "vantage/parameters.hpp"

using namespace vantage;

TEST(Parameters, DefaultsAndTypedAccess) {
  ParamSchema s;
  s.addDouble("step_m", 0.1, "step").range(0.001, 10).withUnit("m");
  s.addInt("n", 24, "views").range(1, 100);
  s.addBool("cache", true, "cache");
  s.addString("mode", "a", "mode").oneOf({"a", "b"});
  s.addOptional("center", ParamType::Vector3, "centre");
  ParamSet p(s);
  EXPECT_DOUBLE_EQ(p.getDouble("step_m"), 0.1);
  EXPECT_EQ(p.getInt("n"), 24);
  EXPECT_DOUBLE_EQ(p.getDouble("n"), 24.0);  // ints convert to double
  EXPECT_TRUE(p.getBool("cache"));
  EXPECT_EQ(p.getString("mode"), "a");
  EXPECT_FALSE(p.has("center"));
  EXPECT_THROW(p.getVector3("center"), std::logic_error);
  EXPECT_THROW(p.getString("n"), std::logic_error);
  EXPECT_THROW(s.addInt("n", 1, "again"), std::logic_error);
}

TEST(Parameters, ConstraintsAreChecked) {
  ParamSchema s;
  auto& d = s.addDouble("x", 1.0, "x").range(0, 2);
  EXPECT_EQ(d.check(ParamValue(1.5)), "");
  EXPECT_EQ(d.check(ParamValue(2.5)), "in [0, 2]");
  EXPECT_EQ(d.check(ParamValue(-1LL)), "in [0, 2]");
  auto& m = s.addString("m", "a", "m").oneOf({"a", "b"});
  EXPECT_EQ(m.check(ParamValue(std::string("c"))), "one of {a, b}");
  auto& lo = s.addDouble("y", 0.0, "y").atLeast(0);
  EXPECT_EQ(lo.check(ParamValue(-0.5)), ">= 0");
  EXPECT_EQ(formatValue(ParamValue(Eigen::Vector3d(1, 2.5, -3))), "[1, 2.5, -3]");
  EXPECT_EQ(formatValue(ParamValue(true)), "true");
}
