// tdoa check INSTANCE: read an instance, report what it holds or exactly what is wrong.
#include "commands.h"
#include "report.h"

#include <tdoa/errors.h>
#include <tdoa/instance_io.h>

#include <iostream>

namespace tdoa::cli {

Run add_check_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("check", "Read an instance file and summarize it (exit 3 if invalid)");
  auto path = std::make_shared<std::string>();
  command->add_option("instance", *path, "Instance file (.csv or .json)")->required();
  return [path] {
    const Instance instance = read_instance(*path);
    std::cout << *path << ": valid instance\n" << describe_instance(instance);
    return static_cast<int>(ExitCode::kOk);
  };
}

}  // namespace tdoa::cli
