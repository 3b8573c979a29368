// Reading and writing instance files: CSV written by hand or exported from a spreadsheet, and the
// same content as JSON. The format is specified in docs/FORMAT.md. Every reader either returns a
// valid instance or throws InputError naming the file, line, column (or JSON pointer) and reason.
#pragma once

#include <tdoa/instance.h>

#include <string>
#include <string_view>

namespace tdoa {

enum class InstanceFormat { kCsv, kJson };

// What a method needs beyond a valid instance, checked by the readers so that a violation is
// reported at its place in the file.
struct InstanceRequirements {
  bool every_entry_heard = false;  // no missing entries
  std::string needed_by;           // who needs it, for the message ("the far-field factorization")
};

// The format a path's extension names: .json (any case) is JSON, anything else CSV.
InstanceFormat instance_format_of(const std::string& path);

// Reads an instance in the format of its extension.
Instance read_instance(const std::string& path, const InstanceRequirements& requirements = {});

// Parse instance text. `file` names the source in error messages.
Instance parse_instance_csv(std::string_view text, const std::string& file = "<input>",
                            const InstanceRequirements& requirements = {});
Instance parse_instance_json(std::string_view text, const std::string& file = "<input>",
                             const InstanceRequirements& requirements = {});

std::string format_instance_csv(const Instance& instance);
std::string format_instance_json(const Instance& instance);

// Writes atomically (temporary file in the same folder, then rename): on any failure the
// destination is left as it was. Throws OutputError on I/O failure.
void write_instance(const Instance& instance, const std::string& path, InstanceFormat format);

// Checks what no single cell shows: counts, signals heard by too few receivers, time differences
// the extent cannot explain. The readers call it; call it yourself on instances you build.
// Throws InputError (located at the instance as a whole: the readers add lines and columns).
void validate_instance(const Instance& instance, const InstanceRequirements& requirements = {});

}  // namespace tdoa
