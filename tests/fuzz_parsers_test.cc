// Seeded mutation fuzzing of every parser: each mutant must be read or rejected with an
// InputError, never crash, hang or throw anything else. The sanitizer build runs it too.
// Bounded by TDOA_FUZZ_ITERATIONS (default 50000 per parser) and TDOA_FUZZ_SECONDS (default 20).
#include "test_support.h"

#include <tdoa/instance_io.h>
#include <tdoa/result_io.h>
#include <tdoa/simulate.h>

#include <chrono>
#include <cstdlib>
#include <random>

namespace tdoa {
namespace {

long env_or(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return value ? std::strtol(value, nullptr, 10) : fallback;
}

const std::vector<std::string> kTokens = {
    ",", ";", "\t", "\"", "\n", "\r\n", "#", "# ", ":", "nan", "NaN", "inf", "-inf", "1e999", "-0",
    "1e-320", "0x10", "+", "-", ".", "e", "# speed: -1\n", "# unit: samples\n", "# mode: toa\n",
    "# extent: 0.001\n", "# dim: 3\n", "# eps: 1e308\n", "null", "true", "[", "]", "{", "}", "\"times\"",
    "\"receivers\"", "\xff", "\xc3", std::string(1, '\0'), "\xEF\xBB\xBF", "999999999999999999999"};

std::string mutate(std::string text, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(text.size() + 1);
    switch (rng() % 7) {
      case 0: if (!text.empty()) text[pick(text.size())] = static_cast<char>(rng()); break;
      case 1: text.insert(at, kTokens[pick(kTokens.size())]); break;
      case 2: text.erase(at, 1 + pick(16)); break;
      case 3: if (at < text.size()) text.insert(pick(text.size()), text.substr(at, 1 + pick(40))); break;
      case 4: text.resize(pick(text.size() + 1)); break;
      case 5: if (!text.empty()) text[pick(text.size())] = "0123456789.,-e\"\n"[rng() % 16]; break;
      case 6: {  // swap two lines
        const std::size_t a = text.find('\n', pick(text.size()));
        const std::size_t b = text.find('\n', pick(text.size()));
        if (a != std::string::npos && b != std::string::npos && a != b) std::swap(text[a], text[b]);
        break;
      }
    }
  }
  return text;
}

// Reads `text` with `parse`; only success or InputError are allowed. Returns true on success.
template <typename Parse>
bool read_or_reject(const std::string& text, Parse parse) {
  try {
    parse(text);
    return true;
  } catch (const InputError& error) {
    EXPECT_FALSE(error.reason().empty());
    EXPECT_EQ(error.where().file, "fuzz");
    return false;
  } catch (const std::exception& other) {
    ADD_FAILURE() << "unexpected exception " << other.what() << " for input:\n" << text;
    return false;
  }
}

template <typename Parse>
void fuzz(const std::vector<std::string>& corpus, Parse parse) {
  const long iterations = env_or("TDOA_FUZZ_ITERATIONS", 50000);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(env_or("TDOA_FUZZ_SECONDS", 20));
  std::mt19937_64 rng(20261212);
  long accepted = 0, done = 0;
  for (; done < iterations && std::chrono::steady_clock::now() < deadline; ++done) {
    const std::string& seed = corpus[static_cast<std::size_t>(rng() % corpus.size())];
    accepted += read_or_reject(mutate(seed, rng), parse) ? 1 : 0;
    if (::testing::Test::HasFailure()) break;
  }
  ::testing::Test::RecordProperty("iterations", static_cast<int>(done));
  ::testing::Test::RecordProperty("accepted", static_cast<int>(accepted));
  EXPECT_GT(done, 100);
}

std::vector<std::string> instance_corpus(bool json) {
  std::vector<std::string> corpus;
  for (const Setup setup : {Setup::kUnitDisc, Setup::kRoom, Setup::kLowDimension}) {
    SimulationOptions options;
    options.setup = setup;
    options.signals = 4;
    options.missing_fraction = 0.2;
    options.receivers = 4;
    const Instance instance = simulate(options).instance;
    corpus.push_back(json ? format_instance_json(instance) : format_instance_csv(instance));
  }
  if (!json) corpus.push_back("# unit: samples\n# sample_rate: 8000\ns;\"a;1\";b;c\n1;100;200;\n2;1;2;3\n");
  return corpus;
}

TEST(FuzzParsers, InstanceCsv) {
  fuzz(instance_corpus(false), [](const std::string& text) {
    const Instance instance = parse_instance_csv(text, "fuzz");
    // Whatever is accepted is valid and writes out to text that reads back the same.
    validate_instance(instance);
    const Instance again = parse_instance_csv(format_instance_csv(instance), "fuzz");
    EXPECT_EQ(again.receivers, instance.receivers);
    EXPECT_EQ(again.signals, instance.signals);
  });
}

TEST(FuzzParsers, InstanceJson) {
  fuzz(instance_corpus(true), [](const std::string& text) {
    const Instance instance = parse_instance_json(text, "fuzz");
    validate_instance(instance);
    const Instance again = parse_instance_json(format_instance_json(instance), "fuzz");
    EXPECT_EQ(again.receivers, instance.receivers);
  });
}

TEST(FuzzParsers, ResultAndTruthJson) {
  const Simulation s = simulate({});
  Result result;
  result.method = "search";
  result.status = status::kUnique;
  Solution solution;
  solution.configuration = s.truth;
  solution.box = Box{Eigen::VectorXd::Zero(5), Eigen::VectorXd::Ones(5)};
  result.solutions.push_back(solution);
  fuzz({format_result_json(result), format_truth_json(s.truth, s.instance)}, [](const std::string& text) {
    const Result parsed = parse_result_json(text, "fuzz");
    parse_result_json(format_result_json(parsed), "fuzz");
  });
}

}  // namespace
}  // namespace tdoa
