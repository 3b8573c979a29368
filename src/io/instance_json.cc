// JSON instances: the same content as the CSV form (docs/FORMAT.md).
#include "io/instance_checks.h"
#include "io/json_util.h"
#include "io/text.h"

#include <tdoa/instance_io.h>

#include <cmath>
#include <limits>

namespace tdoa {
namespace {

constexpr const char* kFormat = "tdoa-instance";
constexpr int kVersion = 1;

class JsonLocator final : public io::InstanceLocator {
 public:
  explicit JsonLocator(std::string file) : file_(std::move(file)) {}
  InputLocation file() const override { return {file_}; }
  InputLocation metadata(const std::string& key) const override { return at("/" + key); }
  InputLocation receiver(int i) const override { return at("/receivers/" + std::to_string(i)); }
  InputLocation signal(int j) const override { return at("/signals/" + std::to_string(j) + "/label"); }
  InputLocation entry(int i, int j) const override {
    return at("/signals/" + std::to_string(j) + "/times/" + std::to_string(i));
  }

 private:
  InputLocation at(std::string pointer) const { return {file_, 0, 0, std::move(pointer)}; }
  std::string file_;
};

}  // namespace

Instance parse_instance_json(std::string_view text, const std::string& file, const InstanceRequirements& requirements) {
  const io::Json document = io::parse_json_document(text, file);
  const io::JsonObjectReader root(document, file, "");
  std::vector<std::string> allowed = {"format", "version", "signal_column", "receivers", "signals"};
  for (const auto& key : io::metadata_keys()) allowed.push_back(key);
  root.reject_unknown(allowed);

  if (root.has("format") && root.string("format") != kFormat) {
    throw InputError(root.where("format"), std::string("format must be '") + kFormat + "'");
  }
  if (root.has("version") && root.number("version") != kVersion) {
    throw InputError(root.where("version"), "unsupported version (this tdoa reads version 1)");
  }

  Instance instance;
  io::MetadataReader metadata(&instance);
  for (const auto& key : io::metadata_keys()) {
    if (!root.has(key.c_str())) continue;
    const io::Json& value = root.get(key.c_str());
    if (value.is_string()) {
      metadata.apply(key, value.get<std::string>(), root.where(key));
    } else if (value.is_number()) {
      metadata.apply(key, value.dump(), root.where(key));
    } else {
      throw InputError(root.where(key), key + " must be a number or a string");
    }
  }
  if (root.has("signal_column")) instance.signal_column = root.string("signal_column");

  const io::Json& receivers = root.get("receivers");
  if (!receivers.is_array()) throw InputError(root.where("receivers"), "expected an array of receiver names");
  for (std::size_t i = 0; i < receivers.size(); ++i) {
    if (!receivers[i].is_string()) {
      throw InputError({file, 0, 0, "/receivers/" + std::to_string(i)}, "a receiver name must be a string");
    }
    instance.receivers.push_back(receivers[i].get<std::string>());
  }

  const io::Json& signals = root.get("signals");
  if (!signals.is_array()) throw InputError(root.where("signals"), "expected an array of signals");
  const int n = instance.num_receivers();
  instance.times.resize(n, static_cast<Eigen::Index>(signals.size()));
  for (std::size_t j = 0; j < signals.size(); ++j) {
    const std::string pointer = "/signals/" + std::to_string(j);
    const io::JsonObjectReader signal(signals[j], file, pointer);
    signal.reject_unknown({"label", "times"});
    instance.signals.push_back(signal.string("label"));
    const io::Json& times = signal.get("times");
    if (!times.is_array() || times.size() != static_cast<std::size_t>(n)) {
      throw InputError(signal.where("times"), "expected an array of " + std::to_string(n) +
                                                  " times (one per receiver, null where not heard)");
    }
    for (int i = 0; i < n; ++i) {
      const io::Json& value = times[static_cast<std::size_t>(i)];
      instance.times(i, static_cast<Eigen::Index>(j)) =
          value.is_null() ? std::numeric_limits<double>::quiet_NaN()
                          : io::json_number(value, {file, 0, 0, pointer + "/times/" + std::to_string(i)});
    }
  }
  io::check_instance(instance, JsonLocator(file), requirements);
  return instance;
}

std::string format_instance_json(const Instance& instance) {
  io::Json out;
  out["format"] = kFormat;
  out["version"] = kVersion;
  if (!instance.name.empty()) out["name"] = instance.name;
  out["speed"] = instance.speed;
  out["length_unit"] = instance.length_unit;
  out["unit"] = to_string(instance.time_unit);
  if (instance.time_unit == TimeUnit::kSamples) out["sample_rate"] = instance.sample_rate;
  if (instance.eps) out["eps"] = *instance.eps;
  out["dim"] = instance.dim;
  if (instance.extent) out["extent"] = *instance.extent;
  if (instance.diameter) out["diameter"] = *instance.diameter;
  if (instance.aperture) out["aperture"] = *instance.aperture;
  if (instance.mode != Mode::kTdoa) out["mode"] = to_string(instance.mode);
  if (instance.receiver_dim) out["receiver_dim"] = *instance.receiver_dim;
  if (instance.sender_dim) out["sender_dim"] = *instance.sender_dim;
  out["signal_column"] = instance.signal_column;
  out["receivers"] = instance.receivers;
  io::Json signals = io::Json::array();
  for (int j = 0; j < instance.num_signals(); ++j) {
    io::Json times = io::Json::array();
    for (int i = 0; i < instance.num_receivers(); ++i) {
      times.push_back(instance.heard(i, j) ? io::Json(instance.times(i, j)) : io::Json(nullptr));
    }
    signals.push_back({{"label", instance.signals[static_cast<std::size_t>(j)]}, {"times", std::move(times)}});
  }
  out["signals"] = std::move(signals);
  return out.dump(2) + "\n";
}

}  // namespace tdoa
