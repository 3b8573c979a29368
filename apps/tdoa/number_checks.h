// Checks of numeric options whose messages a person can read: CLI11's own number ranges print
// their bound, the largest double, in full.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace tdoa::cli {

// A finite number above zero (or, with allow_zero, not below it).
inline CLI::Validator finite_number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool whole = !text.empty() && end == text.c_str() + text.size();
        if (whole && std::isfinite(value) && (allow_zero ? value >= 0 : value > 0)) return "";
        return std::string("must be a ") + (allow_zero ? "finite number not below zero" : "positive finite number") +
               ", not '" + text + "'";
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}

inline const CLI::Validator kPositive = finite_number_check(false);
inline const CLI::Validator kNonNegative = finite_number_check(true);

}  // namespace tdoa::cli
