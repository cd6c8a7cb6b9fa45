// ParamReader, the one reader of detector params: typed values within their ranges, unknown keys caught,
// and errors that name the detector, the key and the value.
#include "graspbench/detector/params.hpp"

#include <gtest/gtest.h>

namespace graspbench {
namespace {

/// One option of each kind, with their defaults.
struct DemoOptions {
  double d = 1.0;
  int i = 2;
  bool b = false;
  std::optional<double> od;
  std::optional<int> oi;
  std::string mode = "fast";
};

DemoOptions read(const std::map<std::string, std::string>& params) {
  DemoOptions o;
  ParamReader r("demo", params);
  r.number("d", o.d, 0.0, 10.0);
  r.integer("i", o.i, 1, 5);
  r.boolean("b", o.b);
  r.number("od", o.od, 0.0, 1.0);
  r.integer("oi", o.oi, 1, 100);
  r.choice("mode", o.mode, {"fast", "exact"});
  r.finish();
  return o;
}

std::string errorOf(const std::map<std::string, std::string>& params) {
  try {
    read(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParamReader, ReadsTypedValuesAndKeepsDefaultsForMissingKeys) {
  const DemoOptions o = read({{"d", "2.5"}, {"b", "true"}, {"oi", "7"}, {"mode", "exact"}});
  EXPECT_EQ(o.d, 2.5);
  EXPECT_EQ(o.i, 2);
  EXPECT_TRUE(o.b);
  EXPECT_FALSE(o.od.has_value());  // unset stays unset: "the detector decides"
  EXPECT_EQ(o.oi, 7);
  EXPECT_EQ(o.mode, "exact");
}

TEST(ParamReader, ErrorsNameDetectorKeyAndValue) {
  EXPECT_EQ(errorOf({{"d", "wide"}}), "detector 'demo': params.d: expected a number, got 'wide'");
  EXPECT_EQ(errorOf({{"d", "11"}}), "detector 'demo': params.d: expected a value in [0, 10], got '11'");
  EXPECT_EQ(errorOf({{"i", "2.5"}}), "detector 'demo': params.i: expected an integer, got '2.5'");
  EXPECT_EQ(errorOf({{"i", "9"}}), "detector 'demo': params.i: expected an integer in [1, 5], got '9'");
  EXPECT_EQ(errorOf({{"od", "high"}}), "detector 'demo': params.od: expected a number, got 'high'");
  EXPECT_EQ(errorOf({{"od", "1.5"}}), "detector 'demo': params.od: expected a value in [0, 1], got '1.5'");
  EXPECT_EQ(errorOf({{"oi", "0"}}), "detector 'demo': params.oi: expected an integer in [1, 100], got '0'");
  EXPECT_EQ(errorOf({{"b", "yes"}}), "detector 'demo': params.b: expected true or false, got 'yes'");
  EXPECT_EQ(errorOf({{"mode", "slow"}}), "detector 'demo': params.mode: expected one of fast, exact, got 'slow'");
  EXPECT_EQ(errorOf({{"dd", "1"}}),
            "detector 'demo': params.dd: unknown option (value '1'); known options: b, d, i, mode, od, oi");
  EXPECT_EQ(errorOf({}), "");
}

}  // namespace
}  // namespace graspbench
