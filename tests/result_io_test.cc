#include "io/text_file.h"
#include "test_support.h"

#include <tdoa/result_io.h>
#include <tdoa/simulate.h>

#include <cmath>

namespace tdoa {
namespace {

unsigned next_seed() {
  static unsigned seed = 1;
  return seed++;
}

Result example_result() {
  Result result;
  result.method = "search";
  result.status = status::kAmbiguous;
  result.message = "two clusters";
  result.eps = 1e-3;
  result.extent = 2.5;
  result.extent_receiver = 3;
  result.diameter = 2;
  for (int k = 0; k < 2; ++k) {
    Solution solution;
    solution.configuration.receivers = testing::random_matrix(2, 4, next_seed());
    solution.configuration.sources = testing::random_matrix(2, 5, next_seed());
    solution.configuration.emission_times = Eigen::VectorXd(testing::random_matrix(5, 1, next_seed()));
    solution.max_residual = k == 0 ? 1e-4 : std::nan("");
    solution.verified = k == 0;
    solution.box = Box{Eigen::VectorXd::Constant(5, -0.1), Eigen::VectorXd::Constant(5, 0.1)};
    result.solutions.push_back(solution);
  }
  result.eps_auto = EpsBracket{2.5e-4, 2.6e-4, false, 7};
  result.stats = {12345, 0.25, 2, "persistent"};
  return result;
}

TEST(ResultJson, RoundTripsEveryField) {
  const Result a = example_result();
  const Result b = parse_result_json(format_result_json(a));
  EXPECT_EQ(b.method, a.method);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.message, a.message);
  EXPECT_EQ(b.eps, a.eps);
  EXPECT_EQ(b.extent, a.extent);
  EXPECT_EQ(b.extent_receiver, 3);
  EXPECT_EQ(b.diameter, 2.0);
  ASSERT_EQ(b.solutions.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.solutions[k].configuration.receivers, a.solutions[k].configuration.receivers);
    EXPECT_EQ(b.solutions[k].configuration.sources, a.solutions[k].configuration.sources);
    EXPECT_EQ(b.solutions[k].configuration.emission_times, a.solutions[k].configuration.emission_times);
    EXPECT_EQ(b.solutions[k].verified, a.solutions[k].verified);
    EXPECT_EQ(b.solutions[k].box->lower, a.solutions[k].box->lower);
  }
  EXPECT_EQ(b.solutions[0].max_residual, 1e-4);
  EXPECT_TRUE(std::isnan(b.solutions[1].max_residual));  // written as null
  EXPECT_EQ(b.stats.nodes, 12345);
  EXPECT_EQ(b.stats.threads, 2);
  EXPECT_EQ(b.stats.narrowing, "persistent");
  ASSERT_TRUE(b.eps_auto.has_value());
  EXPECT_EQ(b.eps_auto->eps_lo, 2.5e-4);
  EXPECT_EQ(b.eps_auto->eps_hi, 2.6e-4);
  EXPECT_FALSE(b.eps_auto->closed);
  EXPECT_EQ(b.eps_auto->searches, 7);
  Result plain = a;
  plain.eps_auto.reset();
  plain.stats.narrowing.clear();
  const std::string plain_text = format_result_json(plain);
  EXPECT_FALSE(parse_result_json(plain_text).eps_auto.has_value());
  EXPECT_EQ(plain_text.find("narrowing"), std::string::npos);  // only where a search narrowed
  EXPECT_TRUE(parse_result_json(plain_text).stats.narrowing.empty());
}

TEST(ResultJson, TruthReadsAsOneSolution) {
  const Simulation simulation = simulate({});
  const Result truth = parse_result_json(format_truth_json(simulation.truth, simulation.instance));
  EXPECT_EQ(truth.status, status::kTruth);
  ASSERT_EQ(truth.solutions.size(), 1u);
  EXPECT_EQ(truth.solutions[0].configuration.receivers, simulation.truth.receivers);
  EXPECT_NO_THROW(check_result_matches(truth, simulation.instance, "t.json"));
}

TEST(ResultJson, MismatchAndMalformedAreInputErrors) {
  const Simulation simulation = simulate({});
  Instance other = simulation.instance;
  other.receivers.push_back("extra");
  other.times.conservativeResize(other.times.rows() + 1, Eigen::NoChange);
  const Result truth = parse_result_json(format_truth_json(simulation.truth, simulation.instance));
  EXPECT_INPUT_ERROR_AT_POINTER(check_result_matches(truth, other, "t.json"), "/receivers", "has 4 receivers");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_result_json(R"({"format": "tdoa-truth", "dim": 2, "receivers": [[0, 0, 0]], "sources": [], "emission_times": []})"),
                                "/receivers/0", "2 coordinates");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_result_json(R"({"format": "tdoa-instance"})"), "/format", "format must be");
  EXPECT_INPUT_ERROR_AT(parse_result_json("{\"format\": "), 1, 12, "invalid JSON");
  std::string bracket = format_result_json(example_result());
  bracket.replace(bracket.find("\"closed\": false"), 15, "\"closed\": 0");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_result_json(bracket), "/eps_auto/closed", "true or false");
  std::string narrowing = format_result_json(example_result());
  narrowing.replace(narrowing.find("\"persistent\""), 12, "\"sometimes\"");
  EXPECT_INPUT_ERROR_AT_POINTER(parse_result_json(narrowing), "/stats/narrowing", "'persistent' or 'backing-off'");
}

TEST(AtomicWrite, ReplacesWholeAndLeavesNoTemporary) {
  const auto dir = testing::scratch_dir("atomic");
  const auto path = dir / "result.json";
  const Result first = example_result(), second = example_result();
  write_result(first, path.string());
  write_result(second, path.string());
  EXPECT_EQ(testing::slurp(path), format_result_json(second));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicWrite, FailureLeavesDestinationsUntouched) {
  const auto dir = testing::scratch_dir("atomic_fail");
  const auto first = dir / "instance.csv";
  std::ofstream(first) << "old";
  // The second file cannot be written, so neither may change.
  EXPECT_THROW(io::write_files_atomically({{first.string(), "new"}, {(dir / "no/such/dir.json").string(), "x"}}),
               OutputError);
  EXPECT_EQ(testing::slurp(first), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_result(example_result(), "/nonexistent/folder/r.json"), OutputError);
}

}  // namespace
}  // namespace tdoa
