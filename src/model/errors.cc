#include <tdoa/errors.h>

namespace tdoa {

std::string InputLocation::to_string() const {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    text += ":" + std::to_string(line);
    if (column > 0) text += ":" + std::to_string(column);
  } else if (!pointer.empty()) {
    text += ": at " + pointer;
  }
  return text;
}

InputError::InputError(InputLocation where, const std::string& reason)
    : std::runtime_error(where.to_string() + ": " + reason),
      where_(std::move(where)),
      reason_(reason) {}

}  // namespace tdoa
