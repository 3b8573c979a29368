// tdoa convert INPUT OUTPUT: between the CSV and JSON forms of an instance.
#include "commands.h"

#include <tdoa/errors.h>
#include <tdoa/instance_io.h>

#include <iostream>

namespace tdoa::cli {

Run add_convert_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("convert", "Convert an instance between CSV and JSON (by extension)");
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  command->add_option("input", *input, "Instance file to read")->required();
  command->add_option("output", *output, "File to write: .json for JSON, else CSV")->required();
  return [input, output] {
    const Instance instance = read_instance(*input);
    write_instance(instance, *output, instance_format_of(*output));
    std::cout << "wrote " << *output << "\n";
    return static_cast<int>(ExitCode::kOk);
  };
}

}  // namespace tdoa::cli
