#include "report.h"

#include <charconv>
#include <cstdio>

namespace tdoa::cli {

std::string exact(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string figure(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

std::string describe_instance(const Instance& instance) {
  int heard = 0;
  for (int j = 0; j < instance.num_signals(); ++j) heard += instance.num_heard(j);
  const int entries = instance.num_receivers() * instance.num_signals();
  const std::string unit = to_string(instance.time_unit);
  std::string out;
  if (!instance.name.empty()) out += "  name      " + instance.name + "\n";
  out += "  size      " + std::to_string(instance.num_receivers()) + " receivers, " +
         std::to_string(instance.num_signals()) + " signals, " + std::to_string(heard) + " of " +
         std::to_string(entries) + " entries heard\n";
  out += "  setup     " + std::to_string(instance.dim) + "-D, " + to_string(instance.mode) + ", speed " +
         exact(instance.speed) + " " + instance.length_unit + "/s, times in " + unit;
  if (instance.time_unit == TimeUnit::kSamples) out += " at " + exact(instance.sample_rate) + " Hz";
  out += "\n";
  if (instance.receiver_dim || instance.sender_dim) {
    out += "  spans     receivers " + (instance.receiver_dim ? std::to_string(*instance.receiver_dim) : "?") +
           "-D, senders " + (instance.sender_dim ? std::to_string(*instance.sender_dim) : "?") + "-D\n";
  }
  out += "  eps       " + (instance.eps ? exact(*instance.eps) + " " + unit : std::string("not given")) + "\n";
  out += "  extent    " + (instance.extent ? exact(*instance.extent) + " " + instance.length_unit
                                            : std::string("not given")) + "\n";
  if (instance.diameter) out += "  diameter  " + exact(*instance.diameter) + " " + instance.length_unit + "\n";
  if (instance.aperture) out += "  aperture  " + exact(*instance.aperture) + " " + instance.length_unit + "\n";
  return out;
}

std::string describe_residual(const Instance& instance, const VerifyReport& report) {
  if (report.worst_receiver < 0) return "no heard entries";
  return "max residual " + figure(report.max_residual) + " " + to_string(instance.time_unit) +
         " at receiver '" + instance.receivers[static_cast<std::size_t>(report.worst_receiver)] +
         "', signal '" + instance.signals[static_cast<std::size_t>(report.worst_signal)] + "' (" +
         std::to_string(report.entries_checked) + " entries)";
}

}  // namespace tdoa::cli
