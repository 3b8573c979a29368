// Helpers shared by the tests.
#pragma once

#include <tdoa/errors.h>
#include <tdoa/result.h>
#include <tdoa/search.h>

#include <Eigen/Core>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <unistd.h>
#include <string>

namespace tdoa::testing {

// Runs `f`, which must throw InputError; returns it (or nullopt after recording a failure).
inline std::optional<InputError> input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return std::nullopt;
}

// A fresh empty folder for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("tdoa_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

// Uniform in [-1, 1], the same on every run and in every test order (unlike Eigen's Random).
inline Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = uniform(engine);
  }
  return m;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Whether x lies in one of the boxes (to rounding).
inline bool encloses(const std::vector<Box>& boxes, const Eigen::VectorXd& x) {
  for (const Box& box : boxes) {
    if (((box.lower.array() - 1e-12) <= x.array()).all() && (x.array() <= (box.upper.array() + 1e-12)).all()) return true;
  }
  return false;
}

// What a search leaves (solution boxes, and for a stopped search the open cells) must hold the
// truth. A stopped search is a fair check too: its open cells are part of its claim. Needs
// keep_boxes.
inline bool encloses(const SearchResult& result, const Eigen::VectorXd& x) {
  return encloses(result.boxes, x) || encloses(result.open, x);
}

}  // namespace tdoa::testing

// Expects an InputError at (line, column) whose reason contains `text`.
#define EXPECT_INPUT_ERROR_AT(statement, expected_line, expected_column, text)          \
  do {                                                                                   \
    const auto error_ = ::tdoa::testing::input_error([&] { statement; });                \
    if (error_) {                                                                        \
      EXPECT_EQ(error_->where().line, expected_line) << error_->what();                  \
      EXPECT_EQ(error_->where().column, expected_column) << error_->what();              \
      EXPECT_NE(error_->reason().find(text), std::string::npos) << error_->what();       \
    }                                                                                    \
  } while (0)

// Expects an InputError at a JSON pointer whose reason contains `text`.
#define EXPECT_INPUT_ERROR_AT_POINTER(statement, expected_pointer, text)                 \
  do {                                                                                   \
    const auto error_ = ::tdoa::testing::input_error([&] { statement; });                \
    if (error_) {                                                                        \
      EXPECT_EQ(error_->where().pointer, expected_pointer) << error_->what();            \
      EXPECT_NE(error_->reason().find(text), std::string::npos) << error_->what();       \
    }                                                                                    \
  } while (0)
