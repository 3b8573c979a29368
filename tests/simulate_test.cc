#include <tdoa/instance_io.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <gtest/gtest.h>

#include <cmath>

namespace tdoa {
namespace {

SimulationOptions with_setup(Setup setup) {
  SimulationOptions options;
  options.setup = setup;
  return options;
}

// Everything lies within the stated extent of receiver 1, every two points within the stated
// diameter of each other, and the instance is valid.
void expect_consistent(const Simulation& s) {
  const Eigen::VectorXd origin = s.truth.receivers.col(0);
  const double extent = *s.instance.extent;
  EXPECT_LE((s.truth.receivers.colwise() - origin).colwise().norm().maxCoeff(), extent);
  EXPECT_LE((s.truth.sources.colwise() - origin).colwise().norm().maxCoeff(), extent);
  if (s.instance.diameter) {
    Eigen::MatrixXd points(s.truth.dim(), s.truth.receivers.cols() + s.truth.sources.cols());
    points << s.truth.receivers, s.truth.sources;
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      EXPECT_LE((points.colwise() - points.col(k)).colwise().norm().maxCoeff(), *s.instance.diameter);
    }
  }
  EXPECT_EQ(s.instance.dim, s.truth.dim());
  EXPECT_NO_THROW(validate_instance(s.instance));
}

TEST(Simulate, UnitDiscAsSchindelhauerWendeberg) {
  const Simulation s = simulate(with_setup(tdoa::Setup::kUnitDisc));
  EXPECT_EQ(s.instance.num_receivers(), 4);
  EXPECT_EQ(s.instance.num_signals(), 20);
  EXPECT_EQ(s.instance.speed, 1);
  EXPECT_LE(s.truth.receivers.colwise().norm().maxCoeff(), 1);
  EXPECT_LE(s.truth.sources.colwise().norm().maxCoeff(), 1);
  EXPECT_EQ(s.instance.diameter, 2.0);  // the unit disc's
  expect_consistent(s);
}

TEST(Simulate, LowDimensionAsAskKuangAstrom) {
  for (const auto& [rd, sd] : {std::pair{2, 3}, {1, 2}, {3, 2}, {2, 1}}) {
    SimulationOptions options = with_setup(tdoa::Setup::kLowDimension);
    options.receiver_dim = rd;
    options.sender_dim = sd;
    const Simulation s = simulate(options);
    EXPECT_EQ(s.instance.dim, std::max(rd, sd));
    EXPECT_EQ(*s.instance.receiver_dim, rd);
    EXPECT_EQ(*s.instance.sender_dim, sd);
    const int dim = s.instance.dim;
    if (rd < dim) {
      EXPECT_EQ(s.truth.receivers.bottomRows(dim - rd).norm(), 0);
    }
    if (sd < dim) {
      EXPECT_EQ(s.truth.sources.bottomRows(dim - sd).norm(), 0);
    }
    EXPECT_GE(s.truth.receivers.minCoeff(), 0);
    EXPECT_LE(s.truth.sources.maxCoeff(), 1);
    expect_consistent(s);
  }
  SimulationOptions bad = with_setup(tdoa::Setup::kLowDimension);
  bad.receiver_dim = 1;
  bad.sender_dim = 3;
  EXPECT_FALSE(bad.validate().empty());
}

TEST(Simulate, FarFieldAsKuangEtAl) {
  for (const double distance : {10.0, 1e7}) {
    SimulationOptions options = with_setup(tdoa::Setup::kFarField);
    options.distance = distance;
    options.receivers = 6;
    const Simulation s = simulate(options);
    // A regular tetrahedron of edge 1, then receivers in the unit cube.
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        EXPECT_NEAR((s.truth.receivers.col(a) - s.truth.receivers.col(b)).norm(), 1, 1e-15);
      }
    }
    const Eigen::VectorXd centre = s.truth.receivers.leftCols(4).rowwise().mean();
    EXPECT_NEAR((s.truth.sources.colwise() - centre).colwise().norm().maxCoeff(), distance, 1e-8 * distance);
    EXPECT_NEAR((s.truth.sources.colwise() - centre).colwise().norm().minCoeff(), distance, 1e-8 * distance);
    // Emission times shifted so that arrivals keep their precision.
    EXPECT_LT(s.instance.times.cwiseAbs().maxCoeff(), 4);
    expect_consistent(s);
  }
}

TEST(Simulate, RoomInMetresAndSeconds) {
  for (const int dim : {2, 3}) {
    SimulationOptions options = with_setup(tdoa::Setup::kRoom);
    options.dim = dim;
    const Simulation s = simulate(options);
    EXPECT_EQ(s.instance.speed, 343);
    EXPECT_EQ(s.instance.time_unit, TimeUnit::kSeconds);
    EXPECT_LE(s.truth.receivers.row(0).maxCoeff(), 8);
    EXPECT_LE(s.truth.receivers.row(1).maxCoeff(), 6);
    expect_consistent(s);
  }
}

TEST(Simulate, DeterministicPerSeed) {
  SimulationOptions options;
  options.gaussian_noise = 1e-3;
  const Simulation a = simulate(options), b = simulate(options);
  EXPECT_EQ(a.instance.times, b.instance.times);
  options.seed = 2;
  EXPECT_NE(simulate(options).instance.times, a.instance.times);
}

TEST(Simulate, UniformNoiseStaysWithinItsBound) {
  SimulationOptions options;
  options.signals = 200;
  options.uniform_noise = 1e-3;
  const Simulation s = simulate(options);
  const VerifyReport report = verify_configuration(s.instance, s.truth, 1e-3 * (1 + 1e-9));
  EXPECT_TRUE(report.pass);
  EXPECT_GT(report.max_residual, 0.9e-3);  // 800 draws: the largest is near the bound
  EXPECT_GE(*s.instance.eps, 1e-3);
}

TEST(Simulate, GaussianNoiseHasItsSigma) {
  SimulationOptions options;
  options.signals = 500;
  options.gaussian_noise = 2e-3;
  const Simulation s = simulate(options);
  double sum = 0, squares = 0;
  int count = 0;
  for (int j = 0; j < s.instance.num_signals(); ++j) {
    for (int i = 0; i < s.instance.num_receivers(); ++i) {
      const double r = entry_residual(s.instance, s.truth, i, j);
      sum += r, squares += r * r, ++count;
    }
  }
  const double mean = sum / count, sigma = std::sqrt(squares / count - mean * mean);
  EXPECT_NEAR(mean, 0, 3 * 2e-3 / std::sqrt(count));
  EXPECT_NEAR(sigma, 2e-3, 0.1 * 2e-3);
  EXPECT_GE(*s.instance.eps, 5 * 2e-3);
}

TEST(Simulate, OutliersAndMissingEntries) {
  SimulationOptions options;
  options.receivers = 6;
  options.signals = 400;
  options.outlier_fraction = 0.1;
  options.outlier_size = 0.05;
  options.missing_fraction = 0.3;
  const Simulation s = simulate(options);
  int heard = 0, outliers = 0;
  for (int j = 0; j < s.instance.num_signals(); ++j) {
    EXPECT_GE(s.instance.num_heard(j), 3);
    for (int i = 0; i < s.instance.num_receivers(); ++i) {
      if (!s.instance.heard(i, j)) continue;
      ++heard;
      const double r = std::abs(entry_residual(s.instance, s.truth, i, j));
      if (r > 1e-9) {
        ++outliers;
        EXPECT_GE(r, 0.025 - 1e-12);
        EXPECT_LE(r, 0.05 + 1e-12);
      }
    }
  }
  const int entries = 6 * 400;
  EXPECT_NEAR(1.0 - static_cast<double>(heard) / entries, 0.3, 0.04);
  EXPECT_NEAR(static_cast<double>(outliers) / heard, 0.1, 0.02);
  EXPECT_FALSE(verify_configuration(s.instance, s.truth, *s.instance.eps).pass);
}

TEST(Simulate, ToaWritesTimesOfFlight) {
  SimulationOptions options;
  options.toa = true;
  const Simulation s = simulate(options);
  EXPECT_EQ(s.instance.mode, Mode::kToa);
  EXPECT_EQ(s.truth.emission_times.norm(), 0);
  EXPECT_NEAR((s.truth.receivers.col(0) - s.truth.sources.col(0)).norm(), s.instance.times(0, 0), 1e-15);
}

// simulate -> file text -> read -> verify, for every setup and kind of noise: the residual is at
// the noise level and within the written eps.
TEST(Simulate, RoundTripsThroughFilesOnEverySetup) {
  for (const tdoa::Setup setup : {tdoa::Setup::kUnitDisc, tdoa::Setup::kLowDimension, tdoa::Setup::kFarField,
                                  tdoa::Setup::kRoom}) {
    for (const int noise : {0, 1, 2}) {
      SimulationOptions options = with_setup(setup);
      options.signals = 50;
      if (noise == 1) options.uniform_noise = 1e-4;
      if (noise == 2) options.gaussian_noise = 1e-4;
      const Simulation s = simulate(options);
      for (const bool json : {false, true}) {
        const Instance read = json ? parse_instance_json(format_instance_json(s.instance))
                                   : parse_instance_csv(format_instance_csv(s.instance));
        const VerifyReport report = verify_configuration(read, s.truth, *read.eps);
        EXPECT_TRUE(report.pass) << to_string(setup) << " noise " << noise;
        if (noise == 0) {
          EXPECT_LE(report.max_residual, 1e-9);
        }
        if (noise == 1) {
          EXPECT_GT(report.max_residual, 0.5e-4);
        }
        if (noise == 2) {
          EXPECT_GT(report.max_residual, 1e-4);  // 200+ Gaussian draws exceed 1 sigma
        }
        EXPECT_LE(report.max_residual, *read.eps);
      }
    }
  }
}

TEST(Simulate, RejectsInvalidOptions) {
  SimulationOptions options;
  options.receivers = 2;
  EXPECT_FALSE(options.validate().empty());
  EXPECT_THROW(simulate(options), std::invalid_argument);
  options = {};
  options.missing_fraction = 1.0;
  EXPECT_FALSE(options.validate().empty());
  options = {};
  options.outlier_fraction = 0.1;
  EXPECT_FALSE(options.validate().empty());  // no outlier size
  options = {};
  options.receiver_dim = 2;
  EXPECT_FALSE(options.validate().empty());  // only for low-dimension
  options = {};
  options.uniform_noise = -1;
  EXPECT_FALSE(options.validate().empty());
}

}  // namespace
}  // namespace tdoa
