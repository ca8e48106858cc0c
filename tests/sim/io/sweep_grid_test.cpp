#include "sim/io/sweep_grid.hpp"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "sim/io/input_error.hpp"
#include "tests/sim/io/io_test_helpers.hpp"

namespace uavsec {
namespace {

using Values = std::vector<std::vector<std::string>>;

Values Single(std::initializer_list<const char*> v) {
  Values out;
  for (const char* s : v) out.push_back({s});
  return out;
}

std::string ErrorOf(const std::function<void()>& f) { return testing::InputErrorOf(f); }

TEST(SweepGridTest, AxisForms) {
  EXPECT_EQ(ParseSweepAxis("jammer.power_w=1,5,10").values, Single({"1", "5", "10"}));
  // step: inclusive of stop, values rounded to 12 digits where that is exact to 1e-12.
  EXPECT_EQ(ParseSweepAxis("jammer.power_w=0.1:0.5:0.1").values, Single({"0.1", "0.2", "0.3", "0.4", "0.5"}));
  EXPECT_EQ(ParseSweepAxis("eve.radius_m=5:20:5").values, Single({"5", "10", "15", "20"}));
  EXPECT_EQ(ParseSweepAxis("eve.radius_m=5:19:5").values, Single({"5", "10", "15"}));
  EXPECT_EQ(ParseSweepAxis("eve.radius_m=5:5:1").values, Single({"5"}));
  EXPECT_EQ(ParseSweepAxis("eve.nominal_position_m[0]=-1:1:0.5").values, Single({"-1", "-0.5", "0", "0.5", "1"}));
  // nK: K evenly spaced values; logK: geometric (by hand: 0.1 * 300^(1/3) = 0.669433...).
  EXPECT_EQ(ParseSweepAxis("mission.flight_time_s=30:90:n4").values, Single({"30", "50", "70", "90"}));
  EXPECT_EQ(ParseSweepAxis("jammer.power_w=1:1000:log4").values, Single({"1", "10", "100", "1000"}));
  const Values pj = ParseSweepAxis("jammer.power_w=0.1:30:log4").values;
  ASSERT_EQ(pj.size(), 4u);
  EXPECT_EQ(pj[1][0], "0.669432950082");  // 0.1 * 300^(1/3) = 0.66943295008216..., 12 digits
  EXPECT_EQ(ParseSweepAxis("jammer.power_w=0.1:30:log7").values[5][0], "11.594918818");
  EXPECT_EQ(pj[3][0], "30");
  // A tie: one value for both keys, or a tuple each.
  const SweepAxis tie = ParseSweepAxis("jammer.nx,jammer.ny=2,(3,4)");
  EXPECT_EQ(tie.keys, (std::vector<std::string>{"jammer.nx", "jammer.ny"}));
  EXPECT_EQ(tie.values, (Values{{"2", "2"}, {"3", "4"}}));
  EXPECT_EQ(tie.label(), "jammer.nx,jammer.ny");
  // Positions are values: their commas do not split the list or a tuple.
  EXPECT_EQ(ParseSweepAxis("eve.nominal_position_m=[100,50,0], [120, 50, 0]").values,
            Single({"[100,50,0]", "[120, 50, 0]"}));
  EXPECT_EQ(ParseSweepAxis("eve.nominal_position_m,eve.radius_m=([100,50,0],5)").values,
            (Values{{"[100,50,0]", "5"}}));
}

TEST(SweepGridTest, AxisErrorsNameTheTextAndTheRule) {
  auto err = [](const std::string& text) { return ErrorOf([&] { ParseSweepAxis(text); }); };
  EXPECT_EQ(err("jammer.power_w=5:1:1"), "--vary jammer.power_w=5:1:1: reversed range: stop 1 < start 5 (list the values to go down)");
  EXPECT_EQ(err("jammer.power_w=1:5:0"), "--vary jammer.power_w=1:5:0: a step of 0");
  EXPECT_NE(err("jammer.power_w=1:5:-1").find("step -1 < 0"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:5:n0").find("an empty range"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=nan:5:1").find("'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:inf:1").find("'inf' is not a finite number"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:5:nan").find("step 'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=0:5:log3").find("needs start > 0"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:5").find("a range is start:stop:step"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:5:n2.5").find("must be an integer"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=").find("an empty list of values"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1,,2").find("an empty value"), std::string::npos);
  EXPECT_NE(err("jammer.power_w").find("expected KEY=LIST"), std::string::npos);
  EXPECT_NE(err("jammer.nx,jammer.nx=2").find("key 'jammer.nx' twice"), std::string::npos);
  EXPECT_NE(err("jammer.nx,jammer.ny=(1,2,3)").find("has 3 values for 2 keys"), std::string::npos);
  EXPECT_NE(err("jammer.nx,jammer.ny=(1,2").find("'(' without ')'"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=0:1e9:1").find("more than 10000 values"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=+-1:5:1").find("'+-1' is not a number"), std::string::npos);
  EXPECT_NE(err("jammer.power_w=1:5:n+3").find("step 'n+3' is not a number"), std::string::npos);
  EXPECT_NE(err("eve.nominal_position_m=[1,[2],3]").find("nested brackets"), std::string::npos);
  EXPECT_NE(err("eve.nominal_position_m=[1,2,3").find("'[' without ']'"), std::string::npos);
}

TEST(SweepGridTest, PointsAreTheGridFirstAxisOutermostAndEveryBadPointIsListed) {
  const Scenario paper = PaperScenario();
  const std::vector<SweepPoint> points =
      BuildSweepPoints(paper, {ParseSweepAxis("jammer.nx,jammer.ny=2,(3,4)"), ParseSweepAxis("jammer.power_w=1,5,10")});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(DescribeSettings(points[0].settings), "jammer.nx=2 jammer.ny=2 jammer.power_w=1");
  EXPECT_EQ(DescribeSettings(points[4].settings), "jammer.nx=3 jammer.ny=4 jammer.power_w=5");
  EXPECT_EQ(points[4].index, 4);
  EXPECT_EQ(points[4].scenario.jammer.nx, 3);
  EXPECT_EQ(points[4].scenario.jammer.ny, 4);
  EXPECT_EQ(points[4].scenario.jammer.power_w, 5.0);
  EXPECT_EQ(points[5].scenario.radio.frequency_hz, paper.radio.frequency_hz);  // the rest is the base's

  const std::string bad = ErrorOf([&] { BuildSweepPoints(paper, {ParseSweepAxis("jammer.nx=0,4,-1")}); });
  EXPECT_EQ(bad,
            "sweep point 0 (jammer.nx=0): jammer.nx = 0: must be >= 1\n"
            "sweep point 2 (jammer.nx=-1): jammer.nx = -1: must be >= 1\n"
            "(2 problems; nothing was run or written)");
  EXPECT_EQ(ErrorOf([&] { BuildSweepPoints(paper, {ParseSweepAxis("jammer.powr=1")}); }),
            "--vary jammer.powr: unknown scenario key 'jammer.powr'; did you mean 'jammer.power_w'?");
  EXPECT_NE(ErrorOf([&] { BuildSweepPoints(paper, {ParseSweepAxis("jammer.nx=2"), ParseSweepAxis("jammer.nx=4")}); })
                .find("varied twice"),
            std::string::npos);
}

TEST(SweepGridTest, FigureNames) {
  EXPECT_EQ(SweepFigureName(ParseSweepAxis("jammer.power_w=1")), "sweep_jammer.power_w.png");
  EXPECT_EQ(SweepFigureName(ParseSweepAxis("eve.nominal_position_m[0],eve.nominal_position_m[1]=(1,2)")),
            "sweep_eve.nominal_position_m_0.png");
}

}  // namespace
}  // namespace uavsec
