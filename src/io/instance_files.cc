#include "io/text_file.h"

#include <tdoa/instance_io.h>

#include <filesystem>

namespace tdoa {

InstanceFormat instance_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json" ? InstanceFormat::kJson : InstanceFormat::kCsv;
}

Instance read_instance(const std::string& path, const InstanceRequirements& requirements) {
  const std::string text = io::read_text_file(path);
  return instance_format_of(path) == InstanceFormat::kJson ? parse_instance_json(text, path, requirements)
                                                           : parse_instance_csv(text, path, requirements);
}

void write_instance(const Instance& instance, const std::string& path, InstanceFormat format) {
  io::write_file_atomically(path, format == InstanceFormat::kJson ? format_instance_json(instance)
                                                                  : format_instance_csv(instance));
}

}  // namespace tdoa
