// JSON reading with errors that say where: line and column for syntax, the JSON pointer for
// content.
#pragma once

#include <tdoa/errors.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tdoa::io {

using Json = nlohmann::ordered_json;

// Parses a document; throws InputError with line and column on a syntax error and on a key that
// occurs twice in one object (which would otherwise silently keep the last value).
Json parse_json_document(std::string_view text, const std::string& file);

// Reads the members of one JSON object, with errors at `pointer` inside `file`.
class JsonObjectReader {
 public:
  JsonObjectReader(const Json& object, std::string file, std::string pointer);

  InputLocation where() const { return {file_, 0, 0, pointer_.empty() ? "/" : pointer_}; }
  InputLocation where(std::string_view key) const;
  std::string child_pointer(std::string_view key) const;

  // Throws on keys not in `allowed` (suggesting the closest one).
  void reject_unknown(const std::vector<std::string>& allowed) const;
  bool has(const char* key) const { return object_.contains(key); }
  const Json& get(const char* key) const;  // required member

  double number(const char* key) const;
  std::int64_t integer(const char* key, std::int64_t lo, std::int64_t hi) const;
  std::string string(const char* key) const;
  // A dim x count matrix from an array of `count` points with `dim` coordinates each.
  Eigen::MatrixXd points(const char* key, int dim) const;
  Eigen::VectorXd numbers(const char* key) const;

 private:
  const Json& object_;
  std::string file_;
  std::string pointer_;
};

// A finite number at `where`.
double json_number(const Json& value, const InputLocation& where);

}  // namespace tdoa::io
