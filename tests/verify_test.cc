#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <gtest/gtest.h>

#include <cmath>

namespace tdoa {
namespace {

TEST(Verify, ExactTruthPassesAtRoundingLevel) {
  const Simulation s = simulate({});
  const VerifyReport report = verify_configuration(s.instance, s.truth, 1e-12);
  EXPECT_TRUE(report.pass);
  EXPECT_EQ(report.entries_checked, 4 * 20);
  EXPECT_LT(report.max_residual, 1e-13);  // rounding bound included
}

TEST(Verify, FindsTheWorstEntryAndCountsViolations) {
  Simulation s = simulate({});
  s.instance.times(2, 7) += 0.01;
  s.instance.times(3, 9) -= 0.002;
  const VerifyReport report = verify_configuration(s.instance, s.truth, 1e-3);
  EXPECT_FALSE(report.pass);
  EXPECT_EQ(report.violations, 2);
  EXPECT_EQ(report.worst_receiver, 2);
  EXPECT_EQ(report.worst_signal, 7);
  EXPECT_NEAR(report.max_residual, 0.01, 1e-12);
  EXPECT_NEAR(entry_residual(s.instance, s.truth, 3, 9), -0.002, 1e-12);
  EXPECT_TRUE(verify_configuration(s.instance, s.truth, 0.0100001).pass);
}

TEST(Verify, CoordinatesTooLargeToResolveEpsNeverPass) {
  // The truth moved 1e12 away, times and emissions with it: exact in real arithmetic, but in
  // double every distance is rounded to about 1e-4, so no residual of 1e-9 can be confirmed.
  Simulation s = simulate({});
  Configuration far = s.truth;
  far.receivers.colwise() += Eigen::Vector2d(1e12, 0);
  far.sources.colwise() += Eigen::Vector2d(1e12, 0);
  const VerifyReport report = verify_configuration(s.instance, far, 1e-9);
  EXPECT_FALSE(report.pass);
  EXPECT_GT(report.max_residual, 1e-9);
  // At ordinary scales the rounding bound is negligible.
  EXPECT_TRUE(verify_configuration(s.instance, s.truth, 1e-13).pass);
}

// Absolute clock readings (about 1.7e9 s, resolved to 2.4e-7 s by a double): arrival minus
// emission is exact there (the two are within a factor 2), so the rounding bound follows the
// difference and a tolerance of 1e-6 s can be confirmed.
TEST(Verify, AbsoluteClockReadingsPass) {
  Simulation s = simulate({});
  const double clock = 1.7e9;
  s.instance.times.array() += clock;
  s.truth.emission_times.array() += clock;
  const VerifyReport report = verify_configuration(s.instance, s.truth, 1e-6);
  EXPECT_TRUE(report.pass) << report.max_residual;
  EXPECT_LT(report.max_residual, 6e-7);
  EXPECT_GT(report.max_residual, 1e-9);  // the readings themselves are rounded
}

TEST(Verify, IgnoresEntriesNotHeard) {
  Simulation s = simulate({});
  s.instance.times(1, 3) = std::nan("");
  const VerifyReport report = verify_configuration(s.instance, s.truth, 1e-12);
  EXPECT_EQ(report.entries_checked, 4 * 20 - 1);
  EXPECT_TRUE(report.pass);
}

TEST(Verify, UsesUnitsAndSpeed) {
  SimulationOptions options;
  options.setup = tdoa::Setup::kRoom;
  Simulation s = simulate(options);
  // The same data in milliseconds: residuals scale with the unit.
  s.instance.time_unit = TimeUnit::kMilliseconds;
  s.instance.times *= 1000;
  s.truth.emission_times *= 1000;
  EXPECT_TRUE(verify_configuration(s.instance, s.truth, 1e-9).pass);
  // A wrong speed does not explain the data.
  s.instance.speed = 340;
  EXPECT_FALSE(verify_configuration(s.instance, s.truth, 1e-3).pass);
}

TEST(Verify, ToaIgnoresEmissionTimes) {
  SimulationOptions options;
  options.toa = true;
  Simulation s = simulate(options);
  s.truth.emission_times.setConstant(5.0);  // known to be zero in TOA mode
  EXPECT_TRUE(verify_configuration(s.instance, s.truth, 1e-12).pass);
}

TEST(Verify, NonFiniteConfigurationNeverPasses) {
  Simulation s = simulate({});
  s.truth.receivers(0, 1) = std::nan("");
  EXPECT_FALSE(verify_configuration(s.instance, s.truth, 1.0).pass);
  Configuration wrong = s.truth;
  wrong.sources.conservativeResize(Eigen::NoChange, 3);
  EXPECT_THROW(verify_configuration(s.instance, wrong, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace tdoa
