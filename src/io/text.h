// Small text helpers shared by the readers and writers.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tdoa::io {

// Byte offset of the first byte that is not valid UTF-8, or nullopt if all is valid.
std::optional<std::size_t> find_invalid_utf8(std::string_view text);

// 1-based column of byte `offset` in `line`, counting code points (what editors show).
int column_of(std::string_view line, std::size_t offset);

// (line, column) of byte `offset` in `text`, both 1-based.
std::pair<int, int> line_and_column(std::string_view text, std::size_t offset);

std::string_view trim(std::string_view text);
std::string lowercase(std::string_view text);

// A finite number written in decimal (leading '+' and surrounding spaces allowed). On failure
// `reason` says why ("not a number", "infinite", "out of range", a hint for decimal commas).
std::optional<double> parse_finite_number(std::string_view text, std::string* reason);

// The shortest text that reads back as exactly `value`.
std::string format_number(double value);

// The candidate closest to `word` by edit distance, if it is close enough to be a likely typo.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

}  // namespace tdoa::io
