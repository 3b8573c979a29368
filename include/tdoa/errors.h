// Errors in what a user hands us, with the place they happened, and the tool's exit codes.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace tdoa {

// Exit codes of the `tdoa` tool. Each value is returned in exactly the situation named.
enum class ExitCode : int {
  kOk = 0,             // the command did what was asked (a search found at least one solution)
  kInternalError = 1,  // a bug: an unexpected exception; please report it
  kUsage = 2,          // the command line is wrong (unknown option, missing argument)
  kBadInput = 3,       // an input file is missing, unreadable, malformed or inconsistent, or
                       // an output file cannot be written
  kNoSolution = 4,     // proven: nothing explains the data (INFEASIBLE), or a solver found none
  kIncomplete = 5,     // a time, node or memory limit (or Ctrl-C) stopped the work early
  kCheckFailed = 6,    // `verify` found a violated entry, or `compare` an error above --max-error
};

// Where in an input file a problem is. Lines and columns are 1-based; 0 means "not known" or
// "the whole file". For JSON documents `pointer` is the RFC 6901 path of the offending value.
struct InputLocation {
  InputLocation(std::string file_name = {}, int line_number = 0, int column_number = 0,
                std::string json_pointer = {})
      : file(std::move(file_name)), line(line_number), column(column_number), pointer(std::move(json_pointer)) {}

  std::string file;
  int line = 0;
  int column = 0;
  std::string pointer;

  // "file:line:column", "file:line", "file: at /pointer" or "file", whichever applies.
  std::string to_string() const;
};

// A problem with user input. what() is "<location>: <reason>", the form compilers use, so that
// editors can jump to it.
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& reason);

  const InputLocation& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  InputLocation where_;
  std::string reason_;
};

// An output file could not be written (folder missing, no permission, disk full). The
// destination is left as it was.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tdoa
