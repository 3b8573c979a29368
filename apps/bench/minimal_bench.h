// tdoa-bench minimal: the numerical study of Ask, Kuang & Astrom (docs/minimal/).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace tdoa::bench {

std::function<int()> add_minimal_command(CLI::App& app, CLI::App** command);

}  // namespace tdoa::bench
