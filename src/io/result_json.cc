// Result and truth files (docs/RESULT.md).
#include "io/json_util.h"
#include "io/text_file.h"

#include <tdoa/result_io.h>

#include <cmath>
#include <limits>

namespace tdoa {
namespace {

constexpr const char* kResultFormat = "tdoa-result";
constexpr const char* kTruthFormat = "tdoa-truth";
constexpr int kVersion = 1;

io::Json points_json(const Eigen::MatrixXd& points) {
  io::Json out = io::Json::array();
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    io::Json point = io::Json::array();
    for (Eigen::Index d = 0; d < points.rows(); ++d) point.push_back(points(d, k));
    out.push_back(std::move(point));
  }
  return out;
}

io::Json numbers_json(const Eigen::VectorXd& values) {
  io::Json out = io::Json::array();
  for (Eigen::Index k = 0; k < values.size(); ++k) out.push_back(values(k));
  return out;
}

io::Json box_json(const Box& box) {
  return {{"lower", numbers_json(box.lower)}, {"upper", numbers_json(box.upper)}};
}

io::Json boxes_json(const std::vector<Box>& boxes) {
  io::Json out = io::Json::array();
  for (const Box& box : boxes) out.push_back(box_json(box));
  return out;
}

Box read_box(const io::JsonObjectReader& reader) {
  Box box{reader.numbers("lower"), reader.numbers("upper")};
  if (box.lower.size() != box.upper.size()) throw InputError(reader.where("upper"), "lower and upper differ in size");
  return box;
}

std::vector<Box> read_boxes(const io::JsonObjectReader& parent, const char* key, const std::string& file) {
  std::vector<Box> boxes;
  if (!parent.has(key)) return boxes;
  const io::Json& array = parent.get(key);
  if (!array.is_array()) throw InputError(parent.where(key), "expected an array of boxes");
  for (std::size_t k = 0; k < array.size(); ++k) {
    boxes.push_back(read_box(io::JsonObjectReader(array[k], file, parent.child_pointer(key) + "/" + std::to_string(k))));
  }
  return boxes;
}

// JSON has no NaN or infinity: a value that is not finite is written as null.
io::Json finite_or_null(double value) { return std::isfinite(value) ? io::Json(value) : io::Json(nullptr); }

void add_configuration(io::Json& out, const Configuration& configuration) {
  out["receivers"] = points_json(configuration.receivers);
  out["sources"] = points_json(configuration.sources);
  out["emission_times"] = numbers_json(configuration.emission_times);
}

Configuration read_configuration(const io::JsonObjectReader& reader, int dim) {
  Configuration configuration;
  configuration.receivers = reader.points("receivers", dim);
  configuration.sources = reader.points("sources", dim);
  configuration.emission_times = reader.numbers("emission_times");
  if (configuration.emission_times.size() != configuration.sources.cols()) {
    throw InputError(reader.where("emission_times"),
                     "expected " + std::to_string(configuration.sources.cols()) +
                         " emission times, one per source");
  }
  return configuration;
}

int read_dim(const io::JsonObjectReader& reader) {
  return static_cast<int>(reader.integer("dim", 2, 3));
}

}  // namespace

std::string format_result_json(const Result& result) {
  io::Json out;
  out["format"] = kResultFormat;
  out["version"] = kVersion;
  out["method"] = result.method;
  out["status"] = result.status;
  if (!result.message.empty()) out["message"] = result.message;
  out["dim"] = result.dim;
  out["length_unit"] = result.length_unit;
  out["time_unit"] = result.time_unit;
  out["eps"] = result.eps ? io::Json(*result.eps) : io::Json(nullptr);
  if (result.extent) {
    out["extent"] = *result.extent;
    out["extent_receiver"] = result.extent_receiver;
  }
  if (result.diameter) out["diameter"] = *result.diameter;
  if (result.aperture) out["aperture"] = *result.aperture;
  if (result.eps_auto) {
    out["eps_auto"] = {{"eps_lo", result.eps_auto->eps_lo}, {"eps_hi", result.eps_auto->eps_hi},
                       {"closed", result.eps_auto->closed}, {"searches", result.eps_auto->searches}};
  }
  io::Json solutions = io::Json::array();
  for (const Solution& solution : result.solutions) {
    io::Json s;
    if (solution.far_field) {
      s["receivers"] = points_json(solution.configuration.receivers);
      s["directions"] = points_json(solution.far_field->directions);
      s["offsets"] = numbers_json(solution.far_field->offsets);
    } else {
      add_configuration(s, solution.configuration);
    }
    if (!solution.note.empty()) s["note"] = solution.note;
    s["max_residual"] = finite_or_null(solution.max_residual);
    s["verified"] = solution.verified;
    if (solution.box) {
      s["box"] = box_json(*solution.box);
      s["box_count"] = solution.box_count;
    }
    if (!solution.boxes.empty()) s["boxes"] = boxes_json(solution.boxes);
    solutions.push_back(std::move(s));
  }
  out["solutions"] = std::move(solutions);
  if (!result.open.empty()) out["open"] = boxes_json(result.open);
  if (!result.box_variables.empty()) out["box_variables"] = result.box_variables;
  out["stats"] = {{"nodes", result.stats.nodes}, {"seconds", result.stats.seconds}, {"threads", result.stats.threads}};
  if (!result.stats.narrowing.empty()) out["stats"]["narrowing"] = result.stats.narrowing;
  return out.dump(2) + "\n";
}

void write_result(const Result& result, const std::string& path) {
  io::write_file_atomically(path, format_result_json(result));
}

Result parse_result_json(std::string_view text, const std::string& file) {
  const io::Json document = io::parse_json_document(text, file);
  const io::JsonObjectReader root(document, file, "");
  const std::string format = root.string("format");
  Result result;
  if (format == kTruthFormat) {
    result.method = "truth";
    result.status = status::kTruth;
    result.dim = read_dim(root);
    if (root.has("length_unit")) result.length_unit = root.string("length_unit");
    if (root.has("time_unit")) result.time_unit = root.string("time_unit");
    Solution solution;
    solution.configuration = read_configuration(root, result.dim);
    solution.max_residual = std::numeric_limits<double>::quiet_NaN();
    result.solutions.push_back(std::move(solution));
    return result;
  }
  if (format != kResultFormat) {
    throw InputError(root.where("format"), "format must be '" + std::string(kResultFormat) + "' or '" +
                                               kTruthFormat + "', not '" + format + "'");
  }
  if (root.integer("version", 0, 1000) != kVersion) {
    throw InputError(root.where("version"), "unsupported version (this tdoa reads version 1)");
  }
  result.method = root.string("method");
  result.status = root.string("status");
  if (root.has("message")) result.message = root.string("message");
  result.dim = read_dim(root);
  result.length_unit = root.string("length_unit");
  result.time_unit = root.string("time_unit");
  if (root.has("eps") && !root.get("eps").is_null()) result.eps = root.number("eps");
  if (root.has("extent")) result.extent = root.number("extent");
  if (root.has("extent_receiver")) result.extent_receiver = static_cast<int>(root.integer("extent_receiver", 1, 1 << 20));
  if (root.has("diameter")) result.diameter = root.number("diameter");
  if (root.has("aperture")) result.aperture = root.number("aperture");
  if (root.has("eps_auto")) {
    const io::JsonObjectReader bracket(root.get("eps_auto"), file, root.child_pointer("eps_auto"));
    EpsBracket read;
    read.eps_lo = bracket.number("eps_lo");
    read.eps_hi = bracket.number("eps_hi");
    const io::Json& closed = bracket.get("closed");
    if (!closed.is_boolean()) throw InputError(bracket.where("closed"), "expected true or false");
    read.closed = closed.get<bool>();
    read.searches = static_cast<int>(bracket.integer("searches", 0, 1 << 20));
    result.eps_auto = read;
  }

  const io::Json& solutions = root.get("solutions");
  if (!solutions.is_array()) throw InputError(root.where("solutions"), "expected an array of solutions");
  for (std::size_t k = 0; k < solutions.size(); ++k) {
    const io::JsonObjectReader reader(solutions[k], file, "/solutions/" + std::to_string(k));
    Solution solution;
    if (reader.has("directions")) {
      solution.configuration.receivers = reader.points("receivers", result.dim);
      solution.configuration.sources.resize(result.dim, 0);
      FarFieldModel model{reader.points("directions", result.dim), reader.numbers("offsets")};
      if (model.offsets.size() != model.directions.cols()) {
        throw InputError(reader.where("offsets"), "expected " + std::to_string(model.directions.cols()) +
                                                      " offsets, one per direction");
      }
      solution.far_field = std::move(model);
    } else {
      solution.configuration = read_configuration(reader, result.dim);
    }
    if (reader.has("note")) solution.note = reader.string("note");
    const io::Json& residual = reader.get("max_residual");
    solution.max_residual = residual.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                               : reader.number("max_residual");
    const io::Json& verified = reader.get("verified");
    if (!verified.is_boolean()) throw InputError(reader.where("verified"), "expected true or false");
    solution.verified = verified.get<bool>();
    if (reader.has("box")) solution.box = read_box(io::JsonObjectReader(reader.get("box"), file, reader.child_pointer("box")));
    if (reader.has("box_count")) solution.box_count = reader.integer("box_count", 0, std::int64_t{1} << 62);
    solution.boxes = read_boxes(reader, "boxes", file);
    result.solutions.push_back(std::move(solution));
  }
  result.open = read_boxes(root, "open", file);
  if (root.has("box_variables")) {
    const io::Json& names = root.get("box_variables");
    if (!names.is_array()) throw InputError(root.where("box_variables"), "expected an array of names");
    for (const io::Json& name : names) {
      if (!name.is_string()) throw InputError(root.where("box_variables"), "expected an array of names");
      result.box_variables.push_back(name.get<std::string>());
    }
  }
  if (root.has("stats")) {
    const io::JsonObjectReader stats(root.get("stats"), file, "/stats");
    if (stats.has("nodes")) result.stats.nodes = stats.integer("nodes", 0, std::int64_t{1} << 62);
    if (stats.has("seconds")) result.stats.seconds = stats.number("seconds");
    if (stats.has("threads")) result.stats.threads = static_cast<int>(stats.integer("threads", 1, 1 << 20));
    if (stats.has("narrowing")) {
      result.stats.narrowing = stats.string("narrowing");
      if (result.stats.narrowing != "persistent" && result.stats.narrowing != "backing-off") {
        throw InputError(stats.where("narrowing"), "narrowing must be 'persistent' or 'backing-off'");
      }
    }
  }
  return result;
}

Result read_result(const std::string& path) { return parse_result_json(io::read_text_file(path), path); }

std::string format_truth_json(const Configuration& truth, const Instance& instance) {
  io::Json out;
  out["format"] = kTruthFormat;
  out["version"] = kVersion;
  out["dim"] = truth.dim();
  out["length_unit"] = instance.length_unit;
  out["time_unit"] = to_string(instance.time_unit);
  add_configuration(out, truth);
  return out.dump(2) + "\n";
}

void write_truth(const Configuration& truth, const Instance& instance, const std::string& path) {
  io::write_file_atomically(path, format_truth_json(truth, instance));
}

Configuration read_truth(const std::string& path) {
  const Result result = read_result(path);
  if (result.status != status::kTruth) {
    throw InputError({path, 0, 0, "/format"}, "expected a truth file (format 'tdoa-truth')");
  }
  return result.solutions.front().configuration;
}

void check_result_matches(const Result& result, const Instance& instance, const std::string& file) {
  if (result.dim != instance.dim) {
    throw InputError({file, 0, 0, "/dim"}, "dim is " + std::to_string(result.dim) + " but the instance has dim " +
                                               std::to_string(instance.dim));
  }
  if (result.time_unit != to_string(instance.time_unit)) {
    throw InputError({file, 0, 0, "/time_unit"}, "time_unit is '" + result.time_unit +
                                                     "' but the instance's unit is '" +
                                                     to_string(instance.time_unit) + "'");
  }
  for (std::size_t k = 0; k < result.solutions.size(); ++k) {
    const Solution& r = result.solutions[k];
    const Configuration& c = r.configuration;
    const std::string base = result.status == status::kTruth ? "" : "/solutions/" + std::to_string(k);
    if (c.num_receivers() != instance.num_receivers()) {
      throw InputError({file, 0, 0, base + "/receivers"},
                       "has " + std::to_string(c.num_receivers()) + " receivers but the instance has " +
                           std::to_string(instance.num_receivers()));
    }
    const auto signals = r.far_field ? r.far_field->directions.cols() : c.num_sources();
    if (signals != instance.num_signals()) {
      throw InputError({file, 0, 0, base + (r.far_field ? "/directions" : "/sources")},
                       "has " + std::to_string(signals) + (r.far_field ? " directions" : " sources") +
                           " but the instance has " +
                           std::to_string(instance.num_signals()) + " signals");
    }
  }
}

}  // namespace tdoa
