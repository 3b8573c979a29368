#include "test_support.h"

#include <tdoa/instance_io.h>

#include <cmath>

namespace tdoa {
namespace {

const char* kValid =
    "# name: bench test\n"
    "# speed: 340\n"
    "# unit: ms\n"
    "# eps: 0.01\n"
    "# dim: 2\n"
    "# extent: 5\n"
    "# diameter: 7\n"
    "# a comment without a colon is ignored\n"
    "## so is a line starting with two hashes: even with a colon\n"
    "event,m1,m2,m3,m4\n"
    "clap1,1.0,2.0,,nan\n"
    "\n"
    "clap2, 1.5 ,1.7,1.9,+2e0\n";

TEST(InstanceCsv, ReadsMetadataNamesAndTimes) {
  const Instance instance = parse_instance_csv(kValid, "a.csv");
  EXPECT_EQ(instance.name, "bench test");
  EXPECT_EQ(instance.speed, 340);
  EXPECT_EQ(instance.time_unit, TimeUnit::kMilliseconds);
  EXPECT_DOUBLE_EQ(instance.speed_per_time_unit(), 0.34);
  EXPECT_EQ(*instance.eps, 0.01);
  EXPECT_EQ(instance.dim, 2);
  EXPECT_EQ(*instance.extent, 5);
  EXPECT_EQ(instance.diameter, 7.0);
  EXPECT_EQ(instance.signal_column, "event");
  EXPECT_EQ(instance.receivers, (std::vector<std::string>{"m1", "m2", "m3", "m4"}));
  EXPECT_EQ(instance.signals, (std::vector<std::string>{"clap1", "clap2"}));
  EXPECT_EQ(instance.times(1, 0), 2.0);
  EXPECT_FALSE(instance.heard(2, 0));
  EXPECT_FALSE(instance.heard(3, 0));
  EXPECT_EQ(instance.num_heard(0), 2);
  EXPECT_EQ(instance.times(0, 1), 1.5);
  EXPECT_EQ(instance.times(3, 1), 2.0);
}

TEST(InstanceCsv, DefaultsWithoutMetadata) {
  const Instance instance = parse_instance_csv("s,a,b,c\n1,0,0,0\n2,0,0,0\n");
  EXPECT_EQ(instance.speed, 343);
  EXPECT_EQ(instance.time_unit, TimeUnit::kSeconds);
  EXPECT_FALSE(instance.eps);
  EXPECT_FALSE(instance.extent);
  EXPECT_EQ(instance.dim, 2);
  EXPECT_EQ(instance.mode, Mode::kTdoa);
}

TEST(InstanceCsv, ReadsSpreadsheetExports) {
  // Byte-order mark, CRLF, semicolons, quoted names with the delimiter and quotes inside.
  const Instance instance = parse_instance_csv(
      "\xEF\xBB\xBF# unit: samples\r\n# sample_rate: 48000\r\n"
      "signal;\"mic; left\";\"the \"\"middle\"\"\";right\r\nA;100;200;300\r\nB;110;;310\r\n");
  EXPECT_EQ(instance.receivers[0], "mic; left");
  EXPECT_EQ(instance.receivers[1], "the \"middle\"");
  EXPECT_EQ(instance.time_unit, TimeUnit::kSamples);
  EXPECT_DOUBLE_EQ(instance.seconds_per_time_unit(), 1.0 / 48000);
  EXPECT_FALSE(instance.heard(1, 1));
  EXPECT_EQ(instance.times(2, 1), 310);

  const Instance tabs = parse_instance_csv("s\ta\tb\tc\n1\t0.1\t0.2\t0.3\n2\t0\t0\t0\n");
  EXPECT_EQ(tabs.receivers.size(), 3u);
  EXPECT_EQ(tabs.times(2, 0), 0.3);
}

TEST(InstanceCsv, ToaModeAndDimensions) {
  const Instance instance = parse_instance_csv(
      "# mode: toa\n# dim: 3\n# receiver_dim: 2\n# sender_dim: 3\ns,a,b,c\n1,0.1,0.2,0.3\n2,0.1,0.1,0.1\n");
  EXPECT_EQ(instance.mode, Mode::kToa);
  EXPECT_EQ(instance.dim, 3);
  EXPECT_EQ(*instance.receiver_dim, 2);
  EXPECT_EQ(*instance.sender_dim, 3);
}

TEST(InstanceCsv, FormatReadsBackIdentically) {
  Instance instance = parse_instance_csv(kValid);
  instance.receivers[0] = "#1, \"odd\"";   // needs quotes: hash, delimiter, quotes
  instance.signals[1] = "#second";         // would otherwise read as a comment line
  instance.times(0, 0) = 0.1 + 0.2;        // needs all 17 digits
  const Instance again = parse_instance_csv(format_instance_csv(instance));
  EXPECT_EQ(again.receivers, instance.receivers);
  EXPECT_EQ(again.signals, instance.signals);
  EXPECT_EQ(again.name, instance.name);
  EXPECT_EQ(again.time_unit, instance.time_unit);
  EXPECT_EQ(*again.eps, *instance.eps);
  EXPECT_EQ(*again.extent, *instance.extent);
  EXPECT_EQ(again.diameter, instance.diameter);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(again.heard(i, j), instance.heard(i, j));
      if (instance.heard(i, j)) {
        EXPECT_EQ(again.times(i, j), instance.times(i, j));
      }
    }
  }
}

// One test per class of bad input; each checks the line, the column and the reason.

TEST(InstanceCsvErrors, RaggedRows) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0,9\n2,0,0,0\n"), 2, 9, "row has 5 cells but the header has 4");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0\n2,0,0\n"), 3, 6, "row has 3 cells");
}

TEST(InstanceCsvErrors, NotANumber) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,x1,0\n2,0,0,0\n"), 2, 5, "'x1' is not a number");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s;a;b;c\n1;0;0,5;0\n2;0;0;0\n"), 2, 5, "write decimals with '.'");
}

TEST(InstanceCsvErrors, Infinite) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,inf\n2,0,0,0\n"), 2, 7, "not finite");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,-Infinity\n2,0,0,0\n"), 2, 7, "not finite");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,1e400\n2,0,0,0\n"), 2, 7, "out of the range");
}

TEST(InstanceCsvErrors, SpeedNotPositive) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# speed: -343\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "speed must be positive");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# speed: 0\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "speed must be positive");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("#speed: fast\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 2, "'fast' is not a number");
}

TEST(InstanceCsvErrors, DuplicateNames) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,a\n1,0,0,0\n2,0,0,0\n"), 1, 7, "duplicate receiver name 'a'");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\nx,0,0,0\nx,0,0,0\n"), 3, 1, "duplicate signal label 'x'");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,,c\n1,0,0,0\n2,0,0,0\n"), 1, 5, "receiver name is empty");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n,0,0,0\n2,0,0,0\n"), 2, 1, "signal label is empty");
}

TEST(InstanceCsvErrors, UnknownMetadataKeySuggestsTheKnownOne) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# sped: 343\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "did you mean 'speed'?");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# samplerate: 8000\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3,
                        "did you mean 'sample_rate'?");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# weather: 343\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "known keys:");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# eps: 1\n# eps: 2\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 2, 3, "given twice");
}

TEST(InstanceCsvErrors, InvalidMetadataValues) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# unit: minutes\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "s, ms, us or samples");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# dim: 4\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "integer from 2 to 3");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# dim: 2.5\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "integer");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# eps: -1\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "eps must not be negative");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# extent: 0\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "extent must be positive");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# mode: tof\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "tdoa or toa");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# unit: samples\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "no sample_rate");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# sample_rate: 8000\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3,
                        "set 'unit: samples'");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# receiver_dim: 3\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3,
                        "must be from 1 to dim (2)");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n# eps: 1\n1,0,0,0\n2,0,0,0\n"), 2, 3, "before the header");
}

TEST(InstanceCsvErrors, TooFewReceiversOrSignals) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b\n1,0,0\n2,0,0\n"), 0, 0, "too few receivers: 2; every method needs at least 3");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0\n"), 0, 0, "too few signals: 1; every method needs at least 2");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# speed: 1\n\n"), 0, 0, "no header row");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(""), 0, 0, "no header row");
}

TEST(InstanceCsvErrors, SignalHeardByFewerThanTwo) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0\nlate,,0.5,nan\n"), 3, 1,
                        "signal 'late' is heard by 1 receiver(s); it needs at least 2");
}

TEST(InstanceCsvErrors, TimeDifferenceBeyondTheExtent) {
  // Receiver 1 is at most 1 m from every receiver: at 343 m/s a difference above 2.92 ms is
  // impossible; 1 ms is fine, 5 ms is not.
  const std::string head = "# extent: 1\n# unit: ms\n# eps: 0.01\ns,a,b,c\n1,0,1,0.5\n";
  EXPECT_NO_THROW(parse_instance_csv(head + "2,0,2.9,0\n"));
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(head + "2,0,5,0\n"), 6, 5, "larger than extent 1 allows");
  // Without receiver 1, two receivers are at most 2 m apart (5.83 ms): 5.8 ms passes, 6 ms not.
  EXPECT_NO_THROW(parse_instance_csv(head + "2,,5.8,0\n"));
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(head + "2,,6,0\n"), 6, 4, "between 'c' and 'b'");
  // In TOA mode a time of flight beyond 2 extents, or a negative one, is impossible.
  const std::string toa = "# mode: toa\n# extent: 1\n# unit: ms\ns,a,b,c\n1,1,1,1\n";
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(toa + "2,1,7,1\n"), 6, 5, "time of flight 7 ms to 'b'");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(toa + "2,1,-1,1\n"), 6, 5, "negative");
}

TEST(InstanceCsvErrors, TimeDifferenceBeyondTheDiameter) {
  // Every two points are at most 1 m apart: at 343 m/s a signal's times span at most 2.92 ms
  // (plus 2 eps), whichever receivers heard it; with extent 1 alone it could be 5.83 ms.
  const std::string head = "# diameter: 1\n# unit: ms\n# eps: 0.01\ns,a,b,c\n1,0,1,0.5\n";
  const Instance fine = parse_instance_csv(head + "2,,2.9,0\n");
  EXPECT_EQ(fine.diameter, 1.0);
  EXPECT_FALSE(fine.extent);
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(head + "2,,5,0\n"), 6, 4, "larger than diameter 1 allows");
  // With an extent as well, both hold: extent 2 would allow 5 ms between receiver 1 and 'b'.
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# extent: 2\n" + head + "2,0,5,0\n"), 7, 5,
                        "between 'a' and 'b' is larger than diameter 1 allows");
  // In TOA mode a time of flight beyond the diameter is impossible.
  const std::string toa = "# mode: toa\n# diameter: 1\n# unit: ms\ns,a,b,c\n1,1,1,1\n";
  EXPECT_NO_THROW(parse_instance_csv(toa + "2,1,2.9,1\n"));
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(toa + "2,1,3.5,1\n"), 6, 5, "time of flight 3.5 ms to 'b'");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# diameter: -1\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3,
                        "diameter must be positive");
}

TEST(InstanceCsvErrors, MalformedText) {
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,\"a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "quote is not closed");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,\"a\"x,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 6, "text after a closing quote");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0\n2,\xff,0,0\n"), 3, 3, "invalid UTF-8");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(std::string("s,a,b,c\n1,0,\0,0\n", 16)), 2, 5, "NUL byte");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("s,a,b,c\n1,0,0,0\n2\x01,0,0,0\n"), 3, 1, "control character");
}

TEST(InstanceFiles, MissingFileAndFolder) {
  const auto missing = testing::input_error([] { read_instance("/nonexistent/x.csv"); });
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->where().file, "/nonexistent/x.csv");
  EXPECT_NE(missing->reason().find("cannot open"), std::string::npos);
  const auto folder = testing::input_error([] { read_instance("/tmp"); });
  ASSERT_TRUE(folder);
  EXPECT_NE(folder->reason().find("folder"), std::string::npos);
}

TEST(InstanceFiles, ErrorMessagesNameTheFile) {
  const auto dir = testing::scratch_dir("csv_names");
  const std::string path = (dir / "bad.csv").string();
  std::ofstream(path) << "s,a,b,c\n1,0,0,0\n2,0,0,zero\n";
  const auto error = testing::input_error([&] { read_instance(path); });
  ASSERT_TRUE(error);
  EXPECT_EQ(std::string(error->what()), path + ":3:7: time of 'c': 'zero' is not a number");
}

TEST(InstanceValidate, ChecksProgrammaticInstances) {
  Instance instance = parse_instance_csv("s,a,b,c\n1,0,0,0\n2,0,0,0\n");
  EXPECT_NO_THROW(validate_instance(instance));
  instance.receivers[2] = "a";
  EXPECT_THROW(validate_instance(instance), InputError);
  instance.receivers[2] = "c";
  instance.times(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate_instance(instance), InputError);
  instance.times.resize(3, 1);
  EXPECT_THROW(validate_instance(instance), InputError);
}

}  // namespace
}  // namespace tdoa
