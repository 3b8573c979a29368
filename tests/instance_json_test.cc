#include "test_support.h"

#include <tdoa/instance_io.h>

namespace tdoa {
namespace {

const char* kCsv =
    "# speed: 340\n# unit: ms\n# eps: 0.01\n# extent: 5\n# diameter: 6\n"
    "event,m1,m2,m3,m4\nclap1,1.0,2.0,,nan\nclap2,1.5,1.7,1.9,2\n";

const char* kJson = R"({
  "format": "tdoa-instance", "version": 1,
  "speed": 340, "unit": "ms", "eps": 0.01, "extent": 5, "diameter": 6,
  "signal_column": "event",
  "receivers": ["m1", "m2", "m3", "m4"],
  "signals": [
    {"label": "clap1", "times": [1.0, 2.0, null, null]},
    {"label": "clap2", "times": [1.5, 1.7, 1.9, 2]}
  ]
})";

void expect_same(const Instance& a, const Instance& b) {
  EXPECT_EQ(a.receivers, b.receivers);
  EXPECT_EQ(a.signals, b.signals);
  EXPECT_EQ(a.signal_column, b.signal_column);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.time_unit, b.time_unit);
  EXPECT_EQ(a.eps, b.eps);
  EXPECT_EQ(a.extent, b.extent);
  EXPECT_EQ(a.diameter, b.diameter);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.mode, b.mode);
  ASSERT_EQ(a.times.rows(), b.times.rows());
  ASSERT_EQ(a.times.cols(), b.times.cols());
  for (int i = 0; i < a.num_receivers(); ++i) {
    for (int j = 0; j < a.num_signals(); ++j) {
      EXPECT_EQ(a.heard(i, j), b.heard(i, j));
      if (a.heard(i, j)) {
        EXPECT_EQ(a.times(i, j), b.times(i, j));
      }
    }
  }
}

TEST(InstanceJson, SameContentAsCsv) {
  expect_same(parse_instance_json(kJson), parse_instance_csv(kCsv));
}

TEST(InstanceJson, FormatRoundTrips) {
  const Instance csv = parse_instance_csv(kCsv);
  expect_same(parse_instance_json(format_instance_json(csv)), csv);
  expect_same(parse_instance_csv(format_instance_csv(parse_instance_json(format_instance_json(csv)))), csv);
}

TEST(InstanceJsonErrors, SyntaxErrorsHaveLineAndColumn) {
  // The column is that of the last character of the offending token (here the string "b").
  EXPECT_INPUT_ERROR_AT(parse_instance_json("{\n  \"speed\": 343,\n  \"receivers\": [\"a\" \"b\"]\n}"), 3, 23,
                        "invalid JSON");
  EXPECT_INPUT_ERROR_AT(parse_instance_json(""), 1, 1, "invalid JSON");
  EXPECT_INPUT_ERROR_AT(parse_instance_json("{\"speed\": 1, \"speed\": 2}"), 0, 0, "occurs twice");
}

TEST(InstanceJsonErrors, ContentErrorsHaveThePointer) {
  const std::string names = R"("receivers": ["a", "b", "c"])";
  const std::string two = R"("signals": [{"label": "1", "times": [0, 0, 0]}, {"label": "2", "times": [0, 0, 0]}])";
  EXPECT_INPUT_ERROR_AT_POINTER(parse_instance_json("{\"sped\": 1, " + names + ", " + two + "}"), "/sped",
                                "did you mean 'speed'?");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_instance_json("{\"speed\": -1, " + names + ", " + two + "}"), "/speed",
                                "speed must be positive");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_instance_json("{\"speed\": true, " + names + ", " + two + "}"), "/speed",
                                "number or a string");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_instance_json("{" + two + "}"), "/", "missing key 'receivers'");
  EXPECT_INPUT_ERROR_AT_POINTER(
      parse_instance_json("{" + names + R"(, "signals": [{"label": "1", "times": [0, 0]}]})"), "/signals/0/times",
      "array of 3 times");
  EXPECT_INPUT_ERROR_AT_POINTER(
      parse_instance_json("{" + names + R"(, "signals": [{"label": "1", "times": [0, "x", 0]}, {"label": "2", "times": [0, 0, 0]}]})"),
      "/signals/0/times/1", "expected a number, found a string");
  EXPECT_INPUT_ERROR_AT_POINTER(
      parse_instance_json(R"({"receivers": ["a", "b", "a"], )" + two + "}"), "/receivers/2",
      "duplicate receiver name 'a'");
  EXPECT_INPUT_ERROR_AT_POINTER(
      parse_instance_json("{" + names + R"(, "signals": [{"label": "1", "times": [0, 0, 0]}, {"label": "2", "times": [null, 0, null]}]})"),
      "/signals/1/label", "heard by 1 receiver");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_instance_json(R"({"format": "tdoa-result", )" + names + ", " + two + "}"),
                                "/format", "format must be 'tdoa-instance'");
}

}  // namespace
}  // namespace tdoa
