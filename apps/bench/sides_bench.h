// tdoa-bench sides: the sender side against n for m = 3 (TDOA) and for TOA, and both sides on
// the instances both can solve, in one run (docs/SENDERS.md).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace tdoa::bench {

std::function<int()> add_sides_command(CLI::App& app, CLI::App** command);

}  // namespace tdoa::bench
