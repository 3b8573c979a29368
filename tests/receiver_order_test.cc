// The receiver order the default strategy fixes its gauge on (search/receiver_order.h): which
// receiver goes first, that instances and configurations move consistently, that a search in
// another order encloses the same solutions and reports configurations in the instance's own
// gauge, and that a given extent (about receiver 1) keeps the instance's order while a diameter
// (about every point) lets it change.
#include "search/receiver_order.h"
#include "test_support.h"

#include <tdoa/search.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <algorithm>
#include <cmath>

namespace tdoa {
namespace {

using testing::encloses;

// The unit-disc setup with receiver `near` moved to `offset` from receiver `to` (0-based), exact
// times recomputed, and without the setup's extent and diameter: the search's default extent lets
// it reorder.
Simulation with_close_pair(int near, int to, Eigen::Vector2d offset, std::uint64_t seed, int signals) {
  SimulationOptions options;
  options.signals = signals;
  options.seed = seed;
  Simulation s = simulate(options);
  s.instance.extent.reset();
  s.instance.diameter.reset();
  s.truth.receivers.col(near) = s.truth.receivers.col(to) + offset;
  for (int j = 0; j < s.instance.num_signals(); ++j) {
    for (int i = 0; i < s.instance.num_receivers(); ++i) {
      s.instance.times(i, j) = s.truth.emission_times(j) + (s.truth.receivers.col(i) - s.truth.sources.col(j)).norm();
    }
  }
  return s;
}

TEST(ReceiverOrder, PutsAReceiverOfTheClosestPairFirst) {
  for (const auto& [near, to] : std::vector<std::pair<int, int>>{{3, 1}, {2, 1}, {3, 2}, {1, 0}}) {
    const Simulation s = with_close_pair(near, to, {0.02, -0.01}, 7, 20);
    const std::vector<int> order = search::choose_receiver_order(s.instance);
    ASSERT_EQ(order.size(), 4u);
    EXPECT_TRUE(order[0] == near || order[0] == to) << near << " near " << to;
    // The others keep their order.
    EXPECT_TRUE(std::is_sorted(order.begin() + 1, order.end())) << near << " near " << to;
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2, 3}));
  }
}

TEST(ReceiverOrder, MovesInstancesAndConfigurationsAlike) {
  const Simulation s = with_close_pair(3, 1, {0.02, -0.01}, 7, 10);
  const std::vector<int> order = {3, 0, 2, 1};
  const Instance ordered = search::with_receivers_in_order(s.instance, order);
  const Configuration moved = search::receivers_in_order(s.truth, order);
  EXPECT_EQ(ordered.receivers[0], s.instance.receivers[3]);
  EXPECT_EQ(moved.receivers.col(0), s.truth.receivers.col(3));
  // Only columns moved: the residuals are the same to the bit.
  EXPECT_EQ(verify_configuration(ordered, moved, 1e-9).max_residual,
            verify_configuration(s.instance, s.truth, 1e-9).max_residual);
  EXPECT_EQ(search::receivers_in_order(moved, order, /*back=*/true).receivers, s.truth.receivers);
  EXPECT_EQ(search::ordered_variable_names(order), (std::vector<std::string>{"x1", "x3", "y3", "x2", "y2"}));
}

// Receiver 4 within 0.06 of receiver 2 (an ill-conditioned instance): the default searches with
// one of them at the origin, encloses the truth in that gauge, proves it unique in 0.1 M nodes,
// where the search in the given order is still open after 0.4 M, and reports it (verified, the
// truth) with receiver 1 at the origin.
TEST(ReceiverSearch, ReorderedSearchFindsTheSameSolutionInTheInstancesGauge) {
  const Simulation s = with_close_pair(3, 1, {0.05, -0.03}, 7, 20);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 2e-3;
  options.keep_boxes = true;
  options.max_nodes = 400000;
  const SearchResult reordered = search_receivers(s.instance, options);
  options.reorder = false;
  const SearchResult kept = search_receivers(s.instance, options);
  ASSERT_TRUE(reordered.reordered());
  EXPECT_FALSE(kept.reordered());
  EXPECT_TRUE(reordered.receiver_order[0] == 1 || reordered.receiver_order[0] == 3);
  EXPECT_EQ(reordered.variables, search::ordered_variable_names(reordered.receiver_order));
  EXPECT_NE(reordered.brief_report().find("gauge of receiver"), std::string::npos);
  ASSERT_EQ(reordered.status, SearchStatus::kUnique) << reordered.brief_report();
  EXPECT_EQ(kept.status, SearchStatus::kIncomplete) << kept.brief_report();
  EXPECT_TRUE(encloses(reordered, search_variables_of(s.instance, reordered, s.truth)));
  EXPECT_TRUE(encloses(kept, search_variables_of(s.instance, kept, s.truth)));  // boxes or open cells
  EXPECT_LT(reordered.nodes, kept.nodes);
  const Solution& a = reordered.clusters[0].representative;
  EXPECT_TRUE(a.verified);
  EXPECT_TRUE(verify_configuration(s.instance, a.configuration, 1e-9).pass);
  // The instance's gauge: receiver 1 at the origin, receiver 2 on the x-axis.
  EXPECT_EQ(a.configuration.receivers(0, 0), 0.0);
  EXPECT_EQ(a.configuration.receivers(1, 0), 0.0);
  EXPECT_NEAR(a.configuration.receivers(1, 1), 0.0, 1e-15);
  EXPECT_LT((a.configuration.receivers - to_gauge_frame(s.truth).receivers).cwiseAbs().maxCoeff(), 1e-6);
  // The representative lies in its cluster's hull, in the searched gauge.
  const Eigen::VectorXd x = search_variables_of(s.instance, reordered, a.configuration);
  EXPECT_TRUE(encloses({reordered.clusters[0].hull}, x));
}

// Soundness of the reordered search: on protocol instances, exact and jittered, with the setup's
// diameter (the extent 2, then measured from the receiver at the origin) and without extent and
// diameter (the default extent), what survives encloses the truth, in boxes or open cells.
TEST(ReceiverSearch, ReorderedSearchAlwaysEnclosesTheTruth) {
  int reordered = 0, by_diameter = 0;
  for (const double noise : {0.0, 5e-4}) {
    for (const std::uint64_t seed : {10002u, 10005u, 20001u, 20005u, 20019u}) {
      for (const bool diameter : {true, false}) {
        SimulationOptions simulation;
        simulation.signals = seed < 20000 ? 10 : 20;
        simulation.seed = seed;
        simulation.uniform_noise = noise;
        Simulation s = simulate(simulation);
        if (!diameter) s.instance.extent.reset(), s.instance.diameter.reset();
        SearchOptions options;
        options.eps = noise > 0 ? 2 * noise : 1e-9;
        options.width = 1e-3;
        options.keep_boxes = true;
        options.max_nodes = 60000;
        const SearchResult result = search_receivers(s.instance, options);
        reordered += result.reordered() ? 1 : 0;
        by_diameter += result.reordered() && result.extent_from_diameter && result.extent == 2 ? 1 : 0;
        EXPECT_TRUE(encloses(result, search_variables_of(s.instance, result, s.truth)))
            << "seed " << seed << " noise " << noise << " diameter " << diameter << "\n" << result.brief_report();
      }
    }
  }
  EXPECT_GE(reordered, 12);  // the check must not be vacuous
  EXPECT_GE(by_diameter, 6);
}

// An extent the instance or the options give bounds distances from receiver 1, so the search
// keeps the instance's order; the default extent and a diameter (no larger than a given extent)
// are measured from the receiver at the origin, and the report says so.
TEST(ReceiverSearch, AGivenExtentKeepsTheInstancesOrder) {
  Simulation s = with_close_pair(3, 1, {0.05, -0.03}, 5, 20);
  ASSERT_NE(search::choose_receiver_order(s.instance)[0], 0);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 2e-3;
  options.max_nodes = 1;  // the order is chosen before the search starts
  const SearchResult defaulted = search_receivers(s.instance, options);
  EXPECT_TRUE(defaulted.extent_defaulted);
  EXPECT_TRUE(defaulted.reordered());
  const std::string origin = std::to_string(defaulted.receiver_order[0] + 1);
  EXPECT_NE(defaulted.brief_report().find("default extent from receiver " + origin), std::string::npos)
      << defaulted.brief_report();
  options.extent = 2;
  EXPECT_FALSE(search_receivers(s.instance, options).reordered());
  options.extent.reset();
  s.instance.extent = 2;
  const SearchResult given = search_receivers(s.instance, options);
  EXPECT_FALSE(given.reordered());
  EXPECT_EQ(given.variables, (std::vector<std::string>{"x2", "x3", "y3", "x4", "y4"}));
  // A diameter no larger than the extent is about every point: the order changes, and the
  // diameter is the extent from the receiver at the origin.
  s.instance.diameter = 2;
  const SearchResult diameter = search_receivers(s.instance, options);
  EXPECT_TRUE(diameter.reordered());
  EXPECT_TRUE(diameter.extent_from_diameter);
  EXPECT_FALSE(diameter.extent_defaulted);
  EXPECT_EQ(diameter.extent, 2);
  EXPECT_NE(diameter.brief_report().find("the diameter as extent from receiver " + origin), std::string::npos)
      << diameter.brief_report();
  EXPECT_EQ(diameter.to_result(s.instance).extent_receiver, diameter.receiver_order[0] + 1);
  EXPECT_EQ(diameter.to_result(s.instance).diameter, 2.0);
  // An extent smaller than the diameter says more about receiver 1: that order, that extent.
  s.instance.diameter = 3;
  const SearchResult smaller = search_receivers(s.instance, options);
  EXPECT_FALSE(smaller.reordered());
  EXPECT_EQ(smaller.extent, 2);
  EXPECT_FALSE(smaller.extent_from_diameter);
  EXPECT_EQ(smaller.diameter, 3.0);  // which still bounds every distance
  EXPECT_NE(smaller.brief_report().find("extent 2, diameter 3"), std::string::npos) << smaller.brief_report();
  // The options' diameter counts like the instance's; the paper's strategy keeps the order.
  s.instance.extent.reset(), s.instance.diameter.reset();
  options.diameter = 2.5;
  const SearchResult optioned = search_receivers(s.instance, options);
  EXPECT_TRUE(optioned.reordered());
  EXPECT_EQ(optioned.extent, 2.5);
  options.strategy = SearchStrategy::kPaper;
  EXPECT_FALSE(search_receivers(s.instance, options).reordered());
  options.strategy = SearchStrategy::kDefault;
  options.diameter = -1;
  EXPECT_NE(options.validate(s.instance), "");
}

}  // namespace
}  // namespace tdoa
