#include "io/instance_checks.h"

#include "io/text.h"

#include <tdoa/instance_io.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace tdoa::io {
namespace {

// The smallest problems any method of this library solves (docs/FORMAT.md, "Minimum sizes").
constexpr int kMinReceivers = 3;  // 3 receivers in a plane, 5 senders on a line (Ask et al.)
constexpr int kMinSignals = 2;    // 5 receivers on a line, 2 senders in their plane
constexpr int kMinHeard = 2;      // one time difference is the least a signal can carry

// Input times are rounded decimals; bounds derived from them get this much relative slack so
// that no valid file is rejected for its last digit.
constexpr double kRelativeSlack = 1e-9;

std::string quoted(const std::string& name) { return "'" + name + "'"; }

double parse_number_value(std::string_view key, std::string_view value, const InputLocation& where) {
  std::string reason;
  const std::optional<double> number = parse_finite_number(value, &reason);
  if (!number) throw InputError(where, std::string(key) + ": " + reason);
  return *number;
}

int parse_integer_value(std::string_view key, std::string_view value, const InputLocation& where,
                        int lo, int hi) {
  const double number = parse_number_value(key, value, where);
  if (number != std::floor(number) || number < lo || number > hi) {
    throw InputError(where, std::string(key) + " must be an integer from " + std::to_string(lo) +
                                " to " + std::to_string(hi) + ", not '" + std::string(trim(value)) + "'");
  }
  return static_cast<int>(number);
}

}  // namespace

const std::vector<std::string>& metadata_keys() {
  static const std::vector<std::string> keys = {
      "name", "speed", "length_unit", "unit", "sample_rate", "eps", "dim",
      "extent", "diameter", "aperture", "mode", "receiver_dim", "sender_dim"};
  return keys;
}

const InputLocation* MetadataReader::location(const std::string& key) const {
  const auto it = seen_.find(key);
  return it == seen_.end() ? nullptr : &it->second;
}

void MetadataReader::apply(std::string_view raw_key, std::string_view raw_value,
                           const InputLocation& where) {
  const std::string key = lowercase(trim(raw_key));
  const std::string_view value = trim(raw_value);
  const auto& keys = metadata_keys();
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
    std::string reason = "unknown metadata key '" + std::string(trim(raw_key)) + "'";
    if (const auto suggestion = closest_match(key, keys)) {
      reason += "; did you mean '" + *suggestion + "'?";
    } else {
      std::string list;
      for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
      reason += " (known keys: " + list + ")";
    }
    throw InputError(where, reason);
  }
  if (const InputLocation* before = location(key)) {
    throw InputError(where, "metadata key '" + key + "' given twice (first at " +
                                before->to_string() + ")");
  }
  seen_.emplace(key, where);
  for (const char ch : value) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) throw InputError(where, key + ": value contains a control character");
  }

  Instance& instance = *instance_;
  if (key == "name") {
    instance.name = std::string(value);
  } else if (key == "speed") {
    const double speed = parse_number_value(key, value, where);
    if (speed <= 0) throw InputError(where, "speed must be positive, not " + std::string(value));
    instance.speed = speed;
  } else if (key == "length_unit") {
    if (value.empty()) throw InputError(where, "length_unit must not be empty");
    instance.length_unit = std::string(value);
  } else if (key == "unit") {
    const std::string unit = lowercase(value);
    if (unit == "s") instance.time_unit = TimeUnit::kSeconds;
    else if (unit == "ms") instance.time_unit = TimeUnit::kMilliseconds;
    else if (unit == "us") instance.time_unit = TimeUnit::kMicroseconds;
    else if (unit == "samples") instance.time_unit = TimeUnit::kSamples;
    else throw InputError(where, "unit must be s, ms, us or samples, not '" + std::string(value) + "'");
  } else if (key == "sample_rate") {
    const double rate = parse_number_value(key, value, where);
    if (rate <= 0) throw InputError(where, "sample_rate must be positive, not " + std::string(value));
    instance.sample_rate = rate;
  } else if (key == "eps") {
    const double eps = parse_number_value(key, value, where);
    if (eps < 0) throw InputError(where, "eps must not be negative, not " + std::string(value));
    instance.eps = eps;
  } else if (key == "dim") {
    instance.dim = parse_integer_value(key, value, where, 2, 3);
  } else if (key == "extent") {
    const double extent = parse_number_value(key, value, where);
    if (extent <= 0) throw InputError(where, "extent must be positive, not " + std::string(value));
    instance.extent = extent;
  } else if (key == "diameter") {
    const double diameter = parse_number_value(key, value, where);
    if (diameter <= 0) throw InputError(where, "diameter must be positive, not " + std::string(value));
    instance.diameter = diameter;
  } else if (key == "aperture") {
    const double aperture = parse_number_value(key, value, where);
    if (aperture <= 0) throw InputError(where, "aperture must be positive, not " + std::string(value));
    instance.aperture = aperture;
  } else if (key == "mode") {
    const std::string mode = lowercase(value);
    if (mode == "tdoa") instance.mode = Mode::kTdoa;
    else if (mode == "toa") instance.mode = Mode::kToa;
    else throw InputError(where, "mode must be tdoa or toa, not '" + std::string(value) + "'");
  } else if (key == "receiver_dim") {
    instance.receiver_dim = parse_integer_value(key, value, where, 1, 3);
  } else if (key == "sender_dim") {
    instance.sender_dim = parse_integer_value(key, value, where, 1, 3);
  }
}

void check_instance(const Instance& instance, const InstanceLocator& where,
                    const InstanceRequirements& requirements) {
  const int n = instance.num_receivers();
  const int m = instance.num_signals();

  // Metadata that only makes sense together.
  if (instance.time_unit == TimeUnit::kSamples && !(instance.sample_rate > 0)) {
    throw InputError(where.metadata("unit"), "unit is samples but no sample_rate is given");
  }
  if (instance.time_unit != TimeUnit::kSamples && instance.sample_rate != 0) {
    throw InputError(where.metadata("sample_rate"),
                     std::string("sample_rate is given but unit is ") + to_string(instance.time_unit) +
                         "; set 'unit: samples' or remove sample_rate");
  }
  if (!(instance.speed > 0) || !std::isfinite(instance.speed)) {
    throw InputError(where.metadata("speed"), "speed must be positive and finite");
  }
  if (instance.dim != 2 && instance.dim != 3) {
    throw InputError(where.metadata("dim"), "dim must be 2 or 3");
  }
  for (const auto& [key, value] : {std::pair{"receiver_dim", instance.receiver_dim},
                                   std::pair{"sender_dim", instance.sender_dim}}) {
    if (value && (*value < 1 || *value > instance.dim)) {
      throw InputError(where.metadata(key), std::string(key) + " is " + std::to_string(*value) +
                                                 " but must be from 1 to dim (" +
                                                 std::to_string(instance.dim) + ")");
    }
  }
  if (instance.eps && (!std::isfinite(*instance.eps) || *instance.eps < 0)) {
    throw InputError(where.metadata("eps"), "eps must be finite and not negative");
  }
  if (instance.extent && (!std::isfinite(*instance.extent) || *instance.extent <= 0)) {
    throw InputError(where.metadata("extent"), "extent must be positive and finite");
  }
  if (instance.diameter && (!std::isfinite(*instance.diameter) || *instance.diameter <= 0)) {
    throw InputError(where.metadata("diameter"), "diameter must be positive and finite");
  }
  if (instance.aperture && (!std::isfinite(*instance.aperture) || *instance.aperture <= 0)) {
    throw InputError(where.metadata("aperture"), "aperture must be positive and finite");
  }

  // Names.
  const auto check_name = [](const std::string& name, const InputLocation& at) {
    for (const char ch : name) {
      const auto u = static_cast<unsigned char>(ch);
      if (u < 0x20 || u == 0x7f) throw InputError(at, "name " + quoted(name) + " contains a control character");
    }
  };
  std::map<std::string, int> receiver_index;
  for (int i = 0; i < n; ++i) {
    const std::string& name = instance.receivers[static_cast<std::size_t>(i)];
    if (name.empty()) throw InputError(where.receiver(i), "receiver " + std::to_string(i + 1) + " has no name");
    check_name(name, where.receiver(i));
    const auto [it, inserted] = receiver_index.emplace(name, i);
    if (!inserted) {
      throw InputError(where.receiver(i), "duplicate receiver name " + quoted(name) + " (also at " +
                                              where.receiver(it->second).to_string() + ")");
    }
  }
  std::map<std::string, int> signal_index;
  for (int j = 0; j < m; ++j) {
    const std::string& label = instance.signals[static_cast<std::size_t>(j)];
    if (label.empty()) throw InputError(where.signal(j), "signal " + std::to_string(j + 1) + " has no label");
    check_name(label, where.signal(j));
    const auto [it, inserted] = signal_index.emplace(label, j);
    if (!inserted) {
      throw InputError(where.signal(j), "duplicate signal label " + quoted(label) + " (also at " +
                                            where.signal(it->second).to_string() + ")");
    }
  }

  // Sizes.
  if (n < kMinReceivers) {
    throw InputError(where.file(), "too few receivers: " + std::to_string(n) +
                                       "; every method needs at least 3 (the smallest solvable "
                                       "case is 3 receivers in a plane with 5 senders on a line)");
  }
  if (m < kMinSignals) {
    throw InputError(where.file(), "too few signals: " + std::to_string(m) +
                                       "; every method needs at least 2 (the smallest solvable "
                                       "case is 5 receivers on a line with 2 senders in a plane)");
  }
  if (instance.times.rows() != n || instance.times.cols() != m) {
    throw InputError(where.file(), "the times matrix is " + std::to_string(instance.times.rows()) +
                                       " x " + std::to_string(instance.times.cols()) +
                                       " but there are " + std::to_string(n) + " receivers and " +
                                       std::to_string(m) + " signals");
  }

  // Entries, signal by signal.
  const double c = instance.speed_per_time_unit();
  const double eps = instance.eps.value_or(0.0);
  const std::string unit = to_string(instance.time_unit);
  const auto fmt = [](double v) { return format_number(v); };
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      if (std::isinf(instance.times(i, j))) throw InputError(where.entry(i, j), "time is not finite");
    }
    if (instance.num_heard(j) < kMinHeard) {
      throw InputError(where.signal(j), "signal " + quoted(instance.signals[static_cast<std::size_t>(j)]) +
                                            " is heard by " + std::to_string(instance.num_heard(j)) +
                                            " receiver(s); it needs at least 2 to carry information");
    }
    if (requirements.every_entry_heard) {
      for (int i = 0; i < n; ++i) {
        if (instance.heard(i, j)) continue;
        throw InputError(where.entry(i, j),
                         "signal " + quoted(instance.signals[static_cast<std::size_t>(j)]) + " is not heard by receiver " +
                             quoted(instance.receivers[static_cast<std::size_t>(i)]) + "; " +
                             (requirements.needed_by.empty() ? std::string("this method") : requirements.needed_by) +
                             " needs every receiver to hear every signal");
      }
    }
    if (instance.mode == Mode::kToa) {
      for (int i = 0; i < n; ++i) {
        if (instance.heard(i, j) && instance.times(i, j) < -eps) {
          throw InputError(where.entry(i, j), "time of flight " + fmt(instance.times(i, j)) + " " + unit +
                                                  " is negative (mode is toa)");
        }
      }
    }
    if (!instance.extent && !instance.diameter && !instance.aperture) continue;

    // A time difference cannot exceed the distance between the two receivers, nor a time of
    // flight the distance between source and receiver; `bound` names what limits that distance.
    // `flight`: in TOA mode, b's time of flight (else the difference of a's and b's times).
    auto check_pair = [&](int a, int b, double distance_bound, const char* bound, double bound_value,
                          const char* why, bool flight = true) {
      const bool toa = flight && instance.mode == Mode::kToa;
      const double difference = toa ? instance.times(b, j) : std::abs(instance.times(b, j) - instance.times(a, j));
      const double allowed = (distance_bound / c + 2 * eps) * (1 + kRelativeSlack);
      if (difference > allowed) {
        const std::string& sa = instance.receivers[static_cast<std::size_t>(a)];
        const std::string& sb = instance.receivers[static_cast<std::size_t>(b)];
        std::string what = toa
                               ? "time of flight " + fmt(difference) + " " + unit + " to " + quoted(sb)
                               : "time difference " + fmt(difference) + " " + unit + " between " +
                                     quoted(sa) + " and " + quoted(sb);
        throw InputError(where.entry(b, j),
                         what + " is larger than " + bound + " " + fmt(bound_value) + " allows (" + fmt(allowed) +
                             " " + unit + ": " + why + ", at speed " + fmt(instance.speed) + " " +
                             instance.length_unit + "/s, plus 2 eps); check the times, " + bound + " and speed");
      }
    };
    int lo = -1, hi = -1;  // the earliest and latest arrival
    for (int i = 0; i < n; ++i) {
      if (!instance.heard(i, j)) continue;
      if (lo < 0 || instance.times(i, j) < instance.times(lo, j)) lo = i;
      if (hi < 0 || instance.times(i, j) > instance.times(hi, j)) hi = i;
    }
    if (instance.extent) {
      // Receivers lie within `extent` of receiver 1, so two of them are at most 2 * extent apart
      // and receiver 1 at most `extent` from any.
      const double extent = *instance.extent;
      for (int b = 0; b < n; ++b) {
        if (!instance.heard(b, j)) continue;
        if (instance.heard(0, j) && b != 0 && instance.mode == Mode::kTdoa) {
          check_pair(0, b, extent, "extent", extent, "receiver 1 is at most extent away from every receiver");
        }
        if (instance.mode == Mode::kToa) {
          check_pair(b, b, b == 0 ? extent : 2 * extent, "extent", extent,
                     b == 0 ? "every source is at most extent from receiver 1"
                            : "sources and receivers are at most 2 extent apart");
        }
      }
      if (instance.mode == Mode::kTdoa) {
        check_pair(lo, hi, 2 * extent, "extent", extent, "two receivers are at most 2 extent apart");
      }
    }
    if (instance.diameter) {
      // Every two points of the scene are at most `diameter` apart.
      const double diameter = *instance.diameter;
      if (instance.mode == Mode::kToa) {
        check_pair(hi, hi, diameter, "diameter", diameter, "sources and receivers are at most diameter apart");
      } else {
        check_pair(lo, hi, diameter, "diameter", diameter, "two receivers are at most diameter apart");
      }
    }
    if (instance.aperture) {
      // Two receivers are at most `aperture` apart, and the times of one signal at two receivers
      // differ by at most their distance (over c) whether or not the emission time is known.
      check_pair(lo, hi, *instance.aperture, "aperture", *instance.aperture, "two receivers are at most aperture apart",
                 /*flight=*/false);
    }
  }
}

}  // namespace tdoa::io

namespace tdoa {

void validate_instance(const Instance& instance, const InstanceRequirements& requirements) {
  io::check_instance(instance, io::FileLocator(instance.name.empty() ? "<instance>" : instance.name), requirements);
}

}  // namespace tdoa
