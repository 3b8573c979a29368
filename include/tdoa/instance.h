// An instance: the arrival times of m signals at n synchronized receivers, and what is known
// about the setup (propagation speed, time unit, tolerance, dimension, extent, diameter, aperture).
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace tdoa {

enum class TimeUnit { kSeconds, kMilliseconds, kMicroseconds, kSamples };

enum class Mode {
  kTdoa,  // emission times are unknown (the usual case: sounds, radio bursts)
  kToa,   // emission times are known: every time is a time of flight (arrival - emission)
};

struct Instance {
  std::string name;                         // free text, from `# name:`
  std::vector<std::string> receivers;       // n receiver names, in column order
  std::vector<std::string> signals;         // m signal labels, in row order
  std::string signal_column = "signal";     // the header's first cell

  // times(i, j): arrival time of signal j at receiver i, in `time_unit`; NaN = not heard.
  Eigen::MatrixXd times;

  double speed = 343.0;                     // propagation speed, length units per second
  std::string length_unit = "m";            // the unit of positions (a label only)
  TimeUnit time_unit = TimeUnit::kSeconds;
  double sample_rate = 0.0;                 // Hz; set exactly when time_unit is kSamples
  std::optional<double> eps;                // timing tolerance, in time_unit
  int dim = 2;                              // 2 (plane) or 3 (space)
  std::optional<double> extent;             // every receiver and source is within this
                                            // distance of receiver 1, in length units
  std::optional<double> diameter;           // every two of them (receivers and sources) are
                                            // within this distance of each other (a room's
                                            // diagonal), in length units; implies extent
  std::optional<double> aperture;           // every two receivers are within this distance of
                                            // each other (an array's size), in length units;
                                            // says nothing about the sources
  Mode mode = Mode::kTdoa;
  std::optional<int> receiver_dim;          // dimension spanned by the receivers (<= dim)
  std::optional<int> sender_dim;            // dimension spanned by the senders (<= dim)

  int num_receivers() const { return static_cast<int>(receivers.size()); }
  int num_signals() const { return static_cast<int>(signals.size()); }
  bool heard(int receiver, int signal) const;
  int num_heard(int signal) const;          // receivers that heard this signal

  double seconds_per_time_unit() const;
  // Length units travelled per time unit: converts the times of this instance to distances.
  double speed_per_time_unit() const { return speed * seconds_per_time_unit(); }
};

// "s", "ms", "us", "samples".
const char* to_string(TimeUnit unit);
const char* to_string(Mode mode);

}  // namespace tdoa
