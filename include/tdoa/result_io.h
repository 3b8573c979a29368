// Result files and ground-truth files (JSON; schema in docs/RESULT.md).
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/instance.h>
#include <tdoa/result.h>

#include <string>
#include <string_view>

namespace tdoa {

std::string format_result_json(const Result& result);
// Atomic: temporary file + rename; on failure the destination is untouched. Throws
// OutputError on I/O failure.
void write_result(const Result& result, const std::string& path);

// Reads a result file, or a truth file as a result with one solution and status TRUTH.
// Throws InputError (with line and column for syntax errors, the JSON pointer otherwise).
Result read_result(const std::string& path);
Result parse_result_json(std::string_view text, const std::string& file = "<input>");

// Ground truth: the configuration a simulation used, in its own frame (not the gauge), stored
// apart from the instance so that instances can be shared without it.
std::string format_truth_json(const Configuration& truth, const Instance& instance);
void write_truth(const Configuration& truth, const Instance& instance, const std::string& path);
Configuration read_truth(const std::string& path);

// Throws InputError when the solutions of `result` do not fit `instance` (counts, dimension).
void check_result_matches(const Result& result, const Instance& instance,
                          const std::string& result_file);

}  // namespace tdoa
