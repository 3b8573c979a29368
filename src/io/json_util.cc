#include "io/json_util.h"

#include "io/text.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace tdoa::io {
namespace {

std::string escape_pointer_token(std::string_view token) {
  std::string out;
  for (const char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

const char* type_name(const Json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  return "an object";
}

}  // namespace

Json parse_json_document(std::string_view text, const std::string& file) {
  if (const auto bad = find_invalid_utf8(text)) {
    const auto [line, column] = line_and_column(text, *bad);
    throw InputError({file, line, column}, "invalid UTF-8");
  }
  std::vector<std::set<std::string>> open_objects;
  const Json::parser_callback_t track_keys = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start: open_objects.emplace_back(); break;
      case Json::parse_event_t::object_end: open_objects.pop_back(); break;
      case Json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!open_objects.empty() && !open_objects.back().insert(key).second) {
          throw InputError({file}, "key '" + key + "' occurs twice in one object");
        }
        break;
      }
      default: break;
    }
    return true;
  };
  try {
    return Json::parse(text.begin(), text.end(), track_keys);
  } catch (const Json::parse_error& error) {
    // error.byte is the 1-based position of the character that stopped the parser.
    const std::size_t offset = error.byte > 0 ? error.byte - 1 : 0;
    const auto [line, column] = line_and_column(text, offset);
    std::string reason = error.what();
    // nlohmann's messages start with "[json.exception.parse_error.101] parse error at ...: ".
    if (const auto colon = reason.rfind(": "); colon != std::string::npos) reason = reason.substr(colon + 2);
    throw InputError({file, line, column}, "invalid JSON: " + reason);
  } catch (const Json::exception& error) {
    // Raised while parsing for numbers beyond double range; nlohmann gives no position.
    std::string reason = error.what();
    if (const auto bracket = reason.find("] "); bracket != std::string::npos) reason = reason.substr(bracket + 2);
    throw InputError({file}, "invalid JSON: " + reason);
  }
}

JsonObjectReader::JsonObjectReader(const Json& object, std::string file, std::string pointer)
    : object_(object), file_(std::move(file)), pointer_(std::move(pointer)) {
  if (!object_.is_object()) {
    throw InputError(where(), std::string("expected an object, found ") + type_name(object_));
  }
}

std::string JsonObjectReader::child_pointer(std::string_view key) const {
  return pointer_ + "/" + escape_pointer_token(key);
}

InputLocation JsonObjectReader::where(std::string_view key) const {
  return {file_, 0, 0, child_pointer(key)};
}

void JsonObjectReader::reject_unknown(const std::vector<std::string>& allowed) const {
  for (const auto& item : object_.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
    std::string reason = "unknown key '" + item.key() + "'";
    if (const auto suggestion = closest_match(item.key(), allowed)) {
      reason += "; did you mean '" + *suggestion + "'?";
    }
    throw InputError(where(item.key()), reason);
  }
}

const Json& JsonObjectReader::get(const char* key) const {
  const auto it = object_.find(key);
  if (it == object_.end()) throw InputError(where(), std::string("missing key '") + key + "'");
  return *it;
}

double json_number(const Json& value, const InputLocation& where) {
  if (!value.is_number()) {
    throw InputError(where, std::string("expected a number, found ") + type_name(value));
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(where, "number is not finite");
  return number;
}

double JsonObjectReader::number(const char* key) const { return json_number(get(key), where(key)); }

std::int64_t JsonObjectReader::integer(const char* key, std::int64_t lo, std::int64_t hi) const {
  const double value = number(key);
  if (value != std::floor(value) || value < static_cast<double>(lo) || value > static_cast<double>(hi)) {
    throw InputError(where(key), "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  }
  return static_cast<std::int64_t>(value);
}

std::string JsonObjectReader::string(const char* key) const {
  const Json& value = get(key);
  if (!value.is_string()) {
    throw InputError(where(key), std::string("expected a string, found ") + type_name(value));
  }
  return value.get<std::string>();
}

Eigen::VectorXd JsonObjectReader::numbers(const char* key) const {
  const Json& array = get(key);
  if (!array.is_array()) {
    throw InputError(where(key), std::string("expected an array of numbers, found ") + type_name(array));
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(array.size()));
  for (std::size_t k = 0; k < array.size(); ++k) {
    out(static_cast<Eigen::Index>(k)) =
        json_number(array[k], {file_, 0, 0, child_pointer(key) + "/" + std::to_string(k)});
  }
  return out;
}

Eigen::MatrixXd JsonObjectReader::points(const char* key, int dim) const {
  const Json& array = get(key);
  if (!array.is_array()) {
    throw InputError(where(key), std::string("expected an array of points, found ") + type_name(array));
  }
  Eigen::MatrixXd out(dim, static_cast<Eigen::Index>(array.size()));
  for (std::size_t k = 0; k < array.size(); ++k) {
    const std::string point_pointer = child_pointer(key) + "/" + std::to_string(k);
    const Json& point = array[k];
    if (!point.is_array() || point.size() != static_cast<std::size_t>(dim)) {
      throw InputError({file_, 0, 0, point_pointer},
                       "expected a point with " + std::to_string(dim) + " coordinates");
    }
    for (int d = 0; d < dim; ++d) {
      out(d, static_cast<Eigen::Index>(k)) =
          json_number(point[static_cast<std::size_t>(d)], {file_, 0, 0, point_pointer + "/" + std::to_string(d)});
    }
  }
  return out;
}

}  // namespace tdoa::io
