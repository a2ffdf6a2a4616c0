#include "graph/param.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

using namespace grotto::graph;
using nlohmann::json;

namespace {

ParamDecl points_decl() {
  return table_param("points",
                     {ColumnDecl{"position", ParamType::kVec3, false, Vec3{}, -100, 100, "cm", "p"},
                      ColumnDecl{"tangent", ParamType::kVec3, true, std::monostate{}, -100, 100, "cm", "t"},
                      ColumnDecl{"weight", ParamType::kFloat, false, 1.0, 0, 10, "", "w"}},
                     Table{}, 2, 4, "rows");
}

}  // namespace

TEST(Param, OutOfRangeValuesAreNamedWithTheBound) {
  const auto d = int_param("resolution", 32, 3, 1024, "", "r");
  EXPECT_EQ(check_param_value(d, std::int64_t{2}).value(), "2 is below min 3");
  EXPECT_EQ(check_param_value(d, std::int64_t{5000}).value(), "5000 is above max 1024");
  EXPECT_FALSE(check_param_value(d, std::int64_t{32}).has_value());
}

TEST(Param, NonFiniteFloatsAreRejected) {
  const auto d = float_param("radius", 1, 0, kNoLimit, "cm", "r");
  EXPECT_TRUE(check_param_value(d, std::numeric_limits<double>::quiet_NaN()).has_value());
  EXPECT_TRUE(check_param_value(d, std::numeric_limits<double>::infinity()).has_value());
  EXPECT_FALSE(param_from_text(d, "1e400").ok());  // overflows when parsed
  EXPECT_FALSE(param_from_text(d, "inf").ok());
}

TEST(Param, IntRejectsFractionsAndTextButTakesWholeFloats) {
  const auto d = int_param("n", 1, 0, 10, "", "n");
  EXPECT_FALSE(param_from_json(d, json(2.5)).ok());
  EXPECT_FALSE(param_from_json(d, json("3")).ok());
  EXPECT_EQ(std::get<std::int64_t>(param_from_json(d, json(3.0)).value()), 3);
  EXPECT_FALSE(param_from_json(d, json::parse("18446744073709551615")).ok());
}

TEST(Param, RangeMinAboveMaxIsRejected) {
  const auto d = range_param("scale", {0.8, 1.5}, 0.01, 100, "", "s");
  auto v = param_from_json(d, json::array({1.5, 0.8}));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().message, "min 1.5 is greater than max 0.8");
}

TEST(Param, EnumListsItsChoices) {
  const auto d = enum_param("mode", "a", {"a", "b"}, "m");
  auto v = param_from_json(d, json("c"));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().message, "\"c\" is not one of: a, b");
}

TEST(Param, TableRowsAreCheckedCellByCell) {
  const auto d = points_decl();
  auto ok = param_from_json(d, json::parse(R"([{"position":[0,0,0]},{"position":[1,2,3],"tangent":[0,1,0],"weight":2}])"));
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  const Table& t = std::get<Table>(ok.value());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(t.rows[0][1]));  // absent optional tangent
  EXPECT_EQ(std::get<double>(t.rows[0][2]), 1.0);                     // default weight
  EXPECT_EQ(std::get<Vec3>(t.rows[1][1]), (Vec3{0, 1, 0}));

  auto unknown = param_from_json(d, json::parse(R"([{"position":[0,0,0]},{"posiiton":[1,2,3]}])"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message, "row 1 has unknown column \"posiiton\"");
  auto bad = param_from_json(d, json::parse(R"([{"position":[0,0,0]},{"position":[1,2,300]}])"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "row 1, column \"position\": z 300 is above max 100");
  auto few = param_from_json(d, json::parse(R"([{"position":[0,0,0]}])"));
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().message, "has 1 rows; at least 2 are needed");
  json many = json::array();
  for (int i = 0; i < 100000; ++i) many.push_back({{"position", {0, 0, 0}}});
  auto huge = param_from_json(d, many);
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().message, "has 100000 rows; at most 4 are allowed");
}

TEST(Param, JsonRoundTripIsExact) {
  const auto d = points_decl();
  Table t{{{Vec3{0.1, -2.5, 1e-7}, std::monostate{}, 0.3}, {Vec3{1, 2, 3}, Vec3{0, 1, 0}, 2.0}}};
  const json j = param_to_json(d, t);
  EXPECT_EQ(std::get<Table>(param_from_json(d, j).value()), t);
  const auto f = float_param("x", 0, -10, 10, "", "x");
  EXPECT_EQ(std::get<double>(param_from_json(f, json::parse(param_to_json(f, 0.1).dump())).value()), 0.1);
}

TEST(Param, TextValuesParseForSetOverrides) {
  EXPECT_EQ(std::get<Vec3>(param_from_text(vec3_param("v", {}, -10, 10, "", "v"), "1,2,3").value()),
            (Vec3{1, 2, 3}));
  EXPECT_EQ(std::get<Range>(param_from_text(range_param("r", {}, 0, 10, "", "r"), "[1, 2]").value()),
            (Range{1, 2}));
  EXPECT_EQ(std::get<std::string>(param_from_text(enum_param("m", "a", {"a", "b"}, "m"), "b").value()), "b");
  EXPECT_EQ(std::get<bool>(param_from_text(bool_param("b", false, "b"), "true").value()), true);
  EXPECT_FALSE(param_from_text(float_param("f", 0, 0, 1, "", "f"), "abc").ok());
  EXPECT_FALSE(param_from_text(float_param("f", 0, 0, 1, "", "f"), "nan").ok());
}
