// Arrival times as users record them are often absolute (clock readings such as 1.7e9 s), where
// a double resolves only about 2e-7 s and every distance computed from them loses that much. With
// unknown emission times (TDOA), shifting all of one signal's times by the same amount shifts only
// its emission time, an exact symmetry; so the search works on times relative to each signal's
// earliest arrival and shifts the emission times back at the end.
#pragma once

#include <tdoa/instance.h>
#include <tdoa/search.h>

#include <utility>
#include <vector>

namespace tdoa::search {

struct TimeShift {
  Instance instance;            // the shifted instance (a copy of the original where nothing moved)
  std::vector<double> offsets;  // per signal, what was subtracted from its times (time units)
  bool any = false;
};

// TDOA: each signal's times less its earliest one, where that subtraction is exact for every
// entry of the signal (Sterbenz: 0 < earliest <= t <= 2 earliest); signals where it would not
// be, and TOA instances, stay as they are.
TimeShift shift_arrival_times(const Instance& instance);

// Moves a result of the shifted instance back to the original one: emission times get their
// offsets back and each representative is verified again against the original times (the
// addition rounds); the search coordinates that are emission times (`emission`, as
// Side::emission_coordinates gives them: coordinate, signal) are moved with their bounds widened
// outwards.
void unshift_result(const Instance& original, const TimeShift& shift,
                    const std::vector<std::pair<int, int>>& emission, SearchResult* result);

}  // namespace tdoa::search
