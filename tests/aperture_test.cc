// The aperture: every two receivers within a given distance (an array's size), which the search
// uses to discard receiver boxes and which says nothing about the sources.
#include "search/refined_inside.h"
#include "test_support.h"

#include <tdoa/instance_io.h>
#include <tdoa/search.h>
#include <tdoa/simulate.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tdoa {
namespace {

using testing::encloses;

// The largest distance between two of the truth's receivers.
double spread(const Configuration& truth) {
  double most = 0;
  for (Eigen::Index i = 0; i < truth.receivers.cols(); ++i) {
    for (Eigen::Index k = i + 1; k < truth.receivers.cols(); ++k) {
      most = std::max(most, (truth.receivers.col(i) - truth.receivers.col(k)).norm());
    }
  }
  return most;
}

Simulation compact_array(int n, int m, unsigned seed, double noise = 0, bool toa = false) {
  SimulationOptions options;
  options.setup = Setup::kArray;
  options.receivers = n;
  options.signals = m;
  options.seed = seed;
  options.uniform_noise = noise;
  options.toa = toa;
  return simulate(options);
}

TEST(Aperture, TheArraySetupStatesItAndKeepsItsReceiversWithinIt) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Simulation s = compact_array(6, 5, seed);
    ASSERT_TRUE(s.instance.aperture.has_value());
    EXPECT_EQ(*s.instance.aperture, 0.5);
    EXPECT_EQ(s.instance.diameter, 2.0);
    EXPECT_LE(spread(s.truth), 0.5) << "seed " << seed;
    for (Eigen::Index j = 0; j < s.truth.sources.cols(); ++j) EXPECT_LE(s.truth.sources.col(j).norm(), 1.0);
  }
}

// Soundness: the truth lies in a reported box (or an open cell) with the aperture in use, on the
// receiver side (n = 4 and 5, exact and jittered within eps).
TEST(Aperture, ReceiverSearchEnclosesTheTruthOfCompactArrays) {
  struct Case {
    int n, m;
    double noise, eps;
  };
  const Case cases[] = {{4, 8, 0, 1e-9}, {4, 12, 0, 1e-9}, {4, 20, 0, 1e-9}, {4, 30, 0, 1e-9},
                        {4, 12, 5e-4, 1e-3}, {4, 20, 5e-4, 1e-3}, {5, 10, 0, 1e-9}, {5, 10, 5e-4, 1e-3}};
  unsigned seed = 100;
  for (const Case& c : cases) {
    for (int k = 0; k < 2; ++k, ++seed) {
      const Simulation s = compact_array(c.n, c.m, seed, c.noise);
      SearchOptions options;
      options.eps = c.eps;
      options.width = 1e-3;
      options.keep_boxes = true;
      options.max_seconds = 20;
      const SearchResult result = search_receivers(s.instance, options);
      EXPECT_TRUE(result.aperture_used);
      EXPECT_NE(result.status, SearchStatus::kInfeasible) << result.brief_report();
      EXPECT_TRUE(encloses(result, search_variables_of(s.instance, result, s.truth)))
          << "n " << c.n << " m " << c.m << " seed " << seed << "\n" << result.brief_report();
    }
  }
}

// An aperture as tight as the truth allows (its largest receiver distance, less than a rounding
// error above): the boxes at that distance stay.
TEST(Aperture, TightApertureStillEnclosesTheTruth) {
  for (unsigned seed = 30; seed < 34; ++seed) {
    Simulation s = compact_array(4, 12, seed);
    s.instance.aperture = spread(s.truth) * (1 + 1e-12);
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 1e-3;
    options.keep_boxes = true;
    options.max_seconds = 20;
    const SearchResult result = search_receivers(s.instance, options);
    EXPECT_TRUE(encloses(result, search_variables_of(s.instance, result, s.truth)))
        << "seed " << seed << "\n" << result.brief_report();
  }
}

// The aperture only discards boxes without solutions: with it and without it the search finds the
// same cluster, in far fewer nodes with it.
TEST(Aperture, SameClusterInFarFewerNodes) {
  Simulation s = compact_array(4, 20, 2);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 1e-3;
  const SearchResult with = search_receivers(s.instance, options);
  s.instance.aperture.reset();
  const SearchResult without = search_receivers(s.instance, options);
  EXPECT_FALSE(without.aperture_used);
  ASSERT_EQ(with.status, SearchStatus::kUnique) << with.brief_report();
  ASSERT_EQ(without.status, SearchStatus::kUnique) << without.brief_report();
  const Box& a = with.clusters[0].hull;
  const Box& b = without.clusters[0].hull;
  EXPECT_LE((a.lower - b.lower).cwiseAbs().maxCoeff(), 2 * options.width.value());
  EXPECT_LE((a.upper - b.upper).cwiseAbs().maxCoeff(), 2 * options.width.value());
  EXPECT_LT(4 * with.nodes, without.nodes);  // 1,983 against 16,155 nodes (2026-12-25)
}

// An aperture below the receivers' true spread, but above every time difference (so that the data
// themselves do not contradict it), leaves no configuration: proven infeasible, and said so.
TEST(Aperture, BelowTheTrueSpreadIsInfeasible) {
  const auto largest_difference = [](const Instance& instance) {
    double largest = 0;
    for (int j = 0; j < instance.num_signals(); ++j) {
      const Eigen::VectorXd t = instance.times.col(j);
      largest = std::max(largest, t.maxCoeff() - t.minCoeff());
    }
    return largest;
  };
  // The first seed whose time differences leave room below the spread (speed 1).
  unsigned seed = 3;
  Simulation s = compact_array(4, 10, seed);
  while (largest_difference(s.instance) + 1e-3 >= 0.9 * spread(s.truth) && seed < 60) s = compact_array(4, 10, ++seed);
  const double aperture = largest_difference(s.instance) + 1e-3;
  ASSERT_LT(aperture, 0.9 * spread(s.truth)) << "seed " << seed;
  s.instance.aperture = aperture;
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 1e-3;
  const SearchResult result = search_receivers(s.instance, options);
  EXPECT_EQ(result.status, SearchStatus::kInfeasible) << result.brief_report();
  EXPECT_NE(result.message.find("aperture"), std::string::npos) << result.message;
}

// Options: the option overrides the file's; the paper strategy uses none and says so; nonsense is
// refused.
TEST(Aperture, OptionsAndWhereItIsNotUsed) {
  const Simulation s = compact_array(4, 12, 4);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 2e-2;
  options.aperture = 0.75;
  const SearchResult given = search_receivers(s.instance, options);
  ASSERT_TRUE(given.aperture.has_value());
  EXPECT_EQ(*given.aperture, 0.75);
  EXPECT_NE(given.brief_report().find("aperture 0.75"), std::string::npos) << given.brief_report();
  EXPECT_EQ(given.to_result(s.instance).aperture, 0.75);

  options.strategy = SearchStrategy::kPaper;
  options.max_nodes = 2000;
  const SearchResult paper = search_receivers(s.instance, options);
  EXPECT_FALSE(paper.aperture_used);
  EXPECT_NE(paper.brief_report().find("not used: the paper strategy"), std::string::npos) << paper.brief_report();
  EXPECT_FALSE(paper.to_result(s.instance).aperture.has_value());

  SearchOptions bad;
  bad.eps = 1e-9;
  bad.aperture = -1;
  EXPECT_NE(bad.validate(s.instance).find("aperture"), std::string::npos);
  bad.aperture = std::numeric_limits<double>::infinity();
  EXPECT_NE(bad.validate(s.instance).find("aperture"), std::string::npos);
}

// The ring sides: TOA receivers (the searched boxes are receivers) and TDOA senders (every free
// receiver within the aperture of the anchor) keep the truth; TOA senders cannot use it.
TEST(Aperture, RingSidesEncloseTheTruth) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Simulation toa = compact_array(4, 5, seed, 0, /*toa=*/true);
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 1e-3;
    options.keep_boxes = true;
    options.max_nodes = 100000;  // compact arrays are hard for the sender side: stopped, its open cells count
    const SearchResult receivers = search_receivers(toa.instance, options);
    EXPECT_TRUE(receivers.aperture_used);
    EXPECT_TRUE(encloses(receivers, search_variables_of(toa.instance, receivers, toa.truth))) << receivers.brief_report();

    const SearchResult senders = search_senders(toa.instance, options);
    EXPECT_FALSE(senders.aperture_used);
    EXPECT_NE(senders.brief_report().find("not used: the TOA sender side"), std::string::npos);
    EXPECT_TRUE(encloses(senders, search_variables_of(toa.instance, senders, toa.truth))) << senders.brief_report();

    const Simulation tdoa = compact_array(6, 3, seed);
    options.width = 0.1;
    const SearchResult anchored = search_senders(tdoa.instance, options);
    EXPECT_TRUE(anchored.aperture_used);
    EXPECT_TRUE(encloses(anchored, search_variables_of(tdoa.instance, anchored, tdoa.truth))) << anchored.brief_report();
  }
}

// A configuration that explains the data but has receivers farther apart than the aperture is not
// one the search speaks for: never reported as verified, and the note says why.
TEST(Aperture, NoRepresentativeIsVerifiedBeyondIt) {
  const Simulation s = compact_array(4, 10, 6);
  SearchResult result;
  result.eps = 1e-9;
  result.width = 1e-3;
  result.aperture = 0.9 * spread(s.truth);
  Solution truth;
  truth.configuration = s.truth;
  search::judge_solution(s.instance, result, &truth);  // not used by the search: no verdict on it
  EXPECT_TRUE(truth.verified);
  result.aperture_used = true;
  search::judge_solution(s.instance, result, &truth);
  EXPECT_FALSE(truth.verified);
  EXPECT_NE(truth.note.find("farther apart than the aperture"), std::string::npos) << truth.note;
  result.aperture = spread(s.truth);
  truth.note.clear();
  search::judge_solution(s.instance, result, &truth);
  EXPECT_TRUE(truth.verified) << truth.note;
}

// The bundled compact array (data/array.csv): with the file's aperture the search at the default
// width is UNIQUE with a verified representative; without it, the same search takes seconds.
TEST(Aperture, UniqueAndVerifiedOnTheBundledArray) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/array.csv");
  ASSERT_EQ(instance.aperture, 0.5);
  SearchOptions options;
  options.max_seconds = 60;
  const SearchResult result = search_receivers(instance, options);
  ASSERT_EQ(result.status, SearchStatus::kUnique) << result.brief_report();
  EXPECT_TRUE(result.aperture_used);
  EXPECT_TRUE(result.clusters[0].representative.verified);
  EXPECT_LE(result.clusters[0].representative.max_residual, 1e-9);
}

TEST(Aperture, ReadWrittenAndCheckedInInstanceFiles) {
  const Simulation s = compact_array(4, 6, 5);
  EXPECT_EQ(parse_instance_csv(format_instance_csv(s.instance)).aperture, 0.5);
  EXPECT_EQ(parse_instance_json(format_instance_json(s.instance)).aperture, 0.5);

  // Two receivers at most 1 m apart: at 343 m/s a signal's times span at most 2.92 ms (plus 2
  // eps), in TDOA and TOA mode alike; the aperture bounds no time of flight.
  const std::string head = "# aperture: 1\n# unit: ms\n# eps: 0.01\ns,a,b,c\n1,0,1,0.5\n";
  EXPECT_EQ(parse_instance_csv(head + "2,,2.9,0\n").aperture, 1.0);
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(head + "2,,5,0\n"), 6, 4,
                        "between 'c' and 'b' is larger than aperture 1 allows");
  const std::string toa = "# mode: toa\n" + head;
  EXPECT_NO_THROW(parse_instance_csv(toa + "2,10,12.9,11\n"));
  EXPECT_INPUT_ERROR_AT(parse_instance_csv(toa + "2,10,13.5,11\n"), 7, 6, "larger than aperture 1 allows");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# aperture: -1\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3,
                        "aperture must be positive");
  EXPECT_INPUT_ERROR_AT(parse_instance_csv("# aperture: inf\ns,a,b,c\n1,0,0,0\n2,0,0,0\n"), 1, 3, "aperture");
}

}  // namespace
}  // namespace tdoa
