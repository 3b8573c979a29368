// tdoa: anchor-free self-calibration from arrival times. A table of subcommands.
#include "commands.h"

#include <tdoa/errors.h>
#include <tdoa/version.h>

#include <iostream>
#include <map>

namespace {

int to_int(tdoa::ExitCode code) { return static_cast<int>(code); }

}  // namespace

int main(int argc, char** argv) {
  using tdoa::ExitCode;
  CLI::App app{"tdoa: self-calibration of receivers and sources from arrival times.\n"
               "Exit codes: 0 ok, 1 internal error, 2 usage, 3 bad input, 4 no solution,\n"
               "5 incomplete, 6 check failed.",
               "tdoa"};
  app.set_version_flag("--version", tdoa::version());
  app.require_subcommand(1);

  const std::map<std::string, tdoa::cli::Run> commands = {
      {"check", tdoa::cli::add_check_command(app)},
      {"convert", tdoa::cli::add_convert_command(app)},
      {"simulate", tdoa::cli::add_simulate_command(app)},
      {"verify", tdoa::cli::add_verify_command(app)},
      {"compare", tdoa::cli::add_compare_command(app)},
      {"solve", tdoa::cli::add_solve_command(app)},
      {"farfield", tdoa::cli::add_farfield_command(app)},
      {"minimal", tdoa::cli::add_minimal_command(app)},
  };

  // CLI11 would only say "A subcommand is required"; name the word it did not know.
  if (argc > 1 && argv[1][0] != '-' && commands.count(argv[1]) == 0) {
    std::string names;
    for (const auto& entry : commands) names += (names.empty() ? "" : ", ") + entry.first;
    std::cerr << "tdoa: unknown command '" << argv[1] << "' (commands: " << names << ")\n";
    return to_int(ExitCode::kUsage);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return to_int(ExitCode::kUsage);
  }

  try {
    for (const auto& [name, run] : commands) {
      if (app.got_subcommand(name)) return run();
    }
    return to_int(ExitCode::kUsage);
  } catch (const tdoa::cli::UsageError& e) {
    std::cerr << "tdoa: usage error: " << e.what() << "\n";
    return to_int(ExitCode::kUsage);
  } catch (const tdoa::InputError& e) {
    std::cerr << "tdoa: error: " << e.what() << "\n";
    return to_int(ExitCode::kBadInput);
  } catch (const tdoa::OutputError& e) {
    std::cerr << "tdoa: error: " << e.what() << "\n";
    return to_int(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << "tdoa: internal error: " << e.what() << "\n";
    return to_int(ExitCode::kInternalError);
  }
}
