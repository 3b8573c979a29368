// The subcommands of the `tdoa` tool. Each adds itself to the app and returns the function that
// runs it once the command line is parsed; the function returns an exit code (tdoa::ExitCode).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace tdoa::cli {

using Run = std::function<int()>;

Run add_check_command(CLI::App& app);
Run add_convert_command(CLI::App& app);
Run add_simulate_command(CLI::App& app);
Run add_verify_command(CLI::App& app);
Run add_compare_command(CLI::App& app);
Run add_solve_command(CLI::App& app);
Run add_farfield_command(CLI::App& app);
Run add_minimal_command(CLI::App& app);

// A command line that parses but makes no sense (exit code kUsage).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tdoa::cli
