// tdoa-bench farfield: the studies of Kuang et al. (docs/far_field/).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace tdoa::bench {

// Adds the subcommand; the returned function runs it once the command line is parsed.
std::function<int()> add_far_field_command(CLI::App& app, CLI::App** command);

}  // namespace tdoa::bench
