#include <tdoa/instance.h>
#include <tdoa/version.h>

#include <cmath>

namespace tdoa {

bool Instance::heard(int receiver, int signal) const {
  return !std::isnan(times(receiver, signal));
}

int Instance::num_heard(int signal) const {
  int count = 0;
  for (int i = 0; i < num_receivers(); ++i) count += heard(i, signal) ? 1 : 0;
  return count;
}

double Instance::seconds_per_time_unit() const {
  switch (time_unit) {
    case TimeUnit::kSeconds: return 1.0;
    case TimeUnit::kMilliseconds: return 1e-3;
    case TimeUnit::kMicroseconds: return 1e-6;
    case TimeUnit::kSamples: return 1.0 / sample_rate;
  }
  return 1.0;
}

const char* to_string(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds: return "s";
    case TimeUnit::kMilliseconds: return "ms";
    case TimeUnit::kMicroseconds: return "us";
    case TimeUnit::kSamples: return "samples";
  }
  return "?";
}

const char* to_string(Mode mode) { return mode == Mode::kToa ? "toa" : "tdoa"; }

const char* version() { return TDOA_VERSION_STRING; }

}  // namespace tdoa
