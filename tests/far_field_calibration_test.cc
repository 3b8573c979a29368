// Far-field calibration of instances: requirements at read time, the result schema, verify and
// compare of far-field solutions, and the near-field start.
#include "test_support.h"

#include <tdoa/compare.h>
#include <tdoa/far_field_calibration.h>
#include <tdoa/instance_io.h>
#include <tdoa/result_io.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <gtest/gtest.h>

namespace tdoa {
namespace {

Simulation far_field_simulation(double distance, int n, int m, std::uint64_t seed) {
  SimulationOptions options;
  options.setup = Setup::kFarField;
  options.distance = distance;
  options.receivers = n;
  options.signals = m;
  options.seed = seed;
  return simulate(options);
}

TEST(FarFieldCalibration, RecoversTheSimulatedArray) {
  // Sources at 1e6 times the array size: the plane-wave model holds to about 1e-7.
  const Simulation s = far_field_simulation(1e6, 6, 12, 3);
  const FarFieldCalibration c = calibrate_far_field(s.instance);
  ASSERT_EQ(c.result.status, "SOLVED") << c.result.message;
  ASSERT_TRUE(c.refinement.has_value());
  ASSERT_EQ(c.result.solutions.size(), 1u);
  const Solution& solution = c.result.solutions[0];
  ASSERT_TRUE(solution.far_field.has_value());
  EXPECT_EQ(solution.configuration.num_sources(), 0);
  // Gauge frame: receiver 1 at the origin, receiver 2 on the x-axis.
  EXPECT_LT(solution.configuration.receivers.col(0).norm(), 1e-15);
  EXPECT_LT(solution.configuration.receivers.col(1).tail(2).norm(), 1e-12);
  const ComparisonReport report = compare_solution(solution, s.truth);
  EXPECT_LT(report.receiver_max, 1e-5);
  EXPECT_LT(report.direction_max, 1e-5);
  // The model residual is what verify_far_field measures, and it is within 1e-6 here.
  EXPECT_TRUE(verify_far_field(s.instance, solution.configuration.receivers, *solution.far_field, 1e-6).pass);
  EXPECT_FALSE(verify_far_field(s.instance, solution.configuration.receivers, *solution.far_field, 1e-12).pass);
}

TEST(FarFieldCalibration, NearFieldStartConvergesWhereThePlaneWaveModelDoesNot) {
  // At distance 10 the far-field model is off by about 0.05: a start, not an answer.
  const Simulation s = far_field_simulation(10, 6, 12, 4);
  FarFieldCalibrationOptions options;
  options.near_field_distance = 10;
  options.eps = 1e-9;
  const FarFieldCalibration c = calibrate_far_field(s.instance, options);
  ASSERT_EQ(c.result.solutions.size(), 2u) << c.result.message;
  const Solution& near = c.result.solutions[0];
  const Solution& far = c.result.solutions[1];
  EXPECT_FALSE(near.far_field.has_value());
  EXPECT_TRUE(far.far_field.has_value());
  EXPECT_FALSE(far.verified);
  EXPECT_TRUE(near.verified) << near.max_residual;
  EXPECT_LT(compare_solution(near, s.truth).receiver_max, 1e-6);
  EXPECT_GT(compare_solution(far, s.truth).receiver_max, 1e-4);
}

TEST(FarFieldCalibration, TimesOfFlightPlaceTheSourcesThemselves) {
  SimulationOptions o;
  o.setup = Setup::kFarField;
  o.distance = 20;
  o.receivers = 6;
  o.signals = 10;
  o.toa = true;
  o.seed = 8;
  const Simulation s = simulate(o);
  FarFieldCalibrationOptions options;
  options.near_field_distance = 1;  // ignored for TOA: the offsets give each source's range
  options.eps = 1e-9;
  const FarFieldCalibration c = calibrate_far_field(s.instance, options);
  ASSERT_EQ(c.result.solutions.size(), 2u) << c.result.message;
  EXPECT_TRUE(c.result.solutions[0].verified) << c.result.solutions[0].max_residual;
  const ComparisonReport near = compare_solution(c.result.solutions[0], s.truth);
  EXPECT_LT(near.receiver_max, 1e-6);
  EXPECT_LT(near.source_max, 1e-5);
  // The start already has each source at about its true range (the far-field model is off by
  // about 1/40 at distance 20), not at the distance asked for.
  const Configuration start = near_field_start(s.instance, c.result.solutions[1], 1.0);
  const Eigen::VectorXd centre = start.receivers.rowwise().mean();
  const Eigen::VectorXd true_centre = s.truth.receivers.rowwise().mean();
  for (int j = 0; j < start.num_sources(); ++j) {
    EXPECT_NEAR((start.sources.col(j) - centre).norm(), (s.truth.sources.col(j) - true_centre).norm(), 0.2);
  }
}

TEST(FarFieldCalibration, PlanarInstanceOfThreeDimensionalDataIsFlagged) {
  SimulationOptions o;
  o.setup = Setup::kFarField;
  o.distance = 1e6;
  o.receivers = 6;
  o.signals = 10;
  Simulation s = simulate(o);
  s.instance.dim = 2;  // a 3-D array read as planar
  const FarFieldCalibration c = calibrate_far_field(s.instance);
  EXPECT_NE(c.result.message.find("is the instance 3-D?"), std::string::npos) << c.result.message;
  for (const Solution& solution : c.result.solutions) EXPECT_FALSE(solution.verified);
}

TEST(FarFieldCalibration, FailureIsAStatusNotAThrow) {
  const Simulation s = far_field_simulation(1e3, 4, 5, 5);  // 5 signals: the metric needs 6
  const FarFieldCalibration c = calibrate_far_field(s.instance);
  EXPECT_EQ(c.result.status, "TOO_FEW_DATA");
  EXPECT_TRUE(c.result.solutions.empty());
  EXPECT_FALSE(c.refinement.has_value());
}

TEST(FarFieldCalibration, MissingEntriesRejectedAtTheirPlace) {
  const std::string csv =
      "# speed: 1\n"
      "signal,a,b,c,d\n"
      "1,0.1,0.2,0.3,0.4\n"
      "2,0.1,,0.3,0.4\n";
  EXPECT_NO_THROW(parse_instance_csv(csv, "x.csv"));
  InstanceRequirements requirements{true, "the far-field factorization"};
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(csv, "x.csv", requirements), 4, 7,
                        "signal '2' is not heard by receiver 'b'; the far-field factorization needs");
  Instance instance = parse_instance_csv(csv, "x.csv");
  EXPECT_THROW(calibrate_far_field(instance), std::invalid_argument);
}

TEST(FarFieldCalibration, ResultFileRoundTrip) {
  const Simulation s = far_field_simulation(1e4, 5, 8, 6);
  const FarFieldCalibration c = calibrate_far_field(s.instance);
  ASSERT_FALSE(c.result.solutions.empty());
  const std::string text = format_result_json(c.result);
  EXPECT_NE(text.find("\"directions\""), std::string::npos);
  EXPECT_NE(text.find("\"offsets\""), std::string::npos);
  EXPECT_EQ(text.find("\"sources\""), std::string::npos);
  const Result read = parse_result_json(text, "r.json");
  check_result_matches(read, s.instance, "r.json");
  ASSERT_EQ(read.solutions.size(), 1u);
  const Solution& a = c.result.solutions[0];
  const Solution& b = read.solutions[0];
  ASSERT_TRUE(b.far_field.has_value());
  EXPECT_EQ(b.configuration.receivers, a.configuration.receivers);
  EXPECT_EQ(b.far_field->directions, a.far_field->directions);
  EXPECT_EQ(b.far_field->offsets, a.far_field->offsets);
  EXPECT_EQ(b.verified, a.verified);
  EXPECT_EQ(verify_solution(s.instance, b, 1e-3).max_residual, verify_solution(s.instance, a, 1e-3).max_residual);

  // A result whose directions do not match the instance is refused with its place.
  Result wrong = read;
  wrong.solutions[0].far_field->directions.conservativeResize(Eigen::NoChange, 7);
  wrong.solutions[0].far_field->offsets.conservativeResize(7);
  EXPECT_INPUT_ERROR_AT_POINTER(check_result_matches(wrong, s.instance, "r.json"), "/solutions/0/directions",
                                "has 7 directions but the instance has 8 signals");
  std::string bad = text;
  bad.replace(bad.find("\"offsets\": ["), 12, "\"offsets\": [1, ");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_result_json(bad, "r.json"), "/solutions/0/offsets", "one per direction");
}

}  // namespace
}  // namespace tdoa
