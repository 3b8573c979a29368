// The minimal cases of Ask, Kuang & Astrom (table 1c) as data: which solver handles which
// dimensions and sizes, and running one on an instance. What `tdoa minimal` uses.
#pragma once

#include <tdoa/instance.h>
#include <tdoa/minimal.h>
#include <tdoa/result.h>

#include <functional>
#include <string>
#include <vector>

namespace tdoa {

using MinimalSolver =
    std::function<int(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions, std::string* reason)>;

struct MinimalCase {
  std::string name;        // the solver's name, e.g. "tdoa_plane_receivers_space_senders_7r4s"
  int receiver_dim = 0;    // dimension the receivers span
  int sender_dim = 0;      // dimension the senders span
  int receivers = 0, senders = 0;
  int table_solutions = 0; // the paper's count (0: unknown)
  MinimalSolver solver;    // empty: not implemented yet
  std::string note;        // how it is solved, or why not yet
};

// Every case of the paper's table, implemented or not, and the all-planar variants.
const std::vector<MinimalCase>& minimal_cases();

// The case for these dimensions and sizes, or for this name; nullptr if none.
const MinimalCase* find_minimal_case(int receiver_dim, int sender_dim, int receivers, int senders);
const MinimalCase* find_minimal_case(const std::string& name);

// Runs the case's solver on the instance's distances (speed times time) and returns every real
// solution as a configuration (sources = senders, emission times = offsets / speed), most
// consistent first, each checked by verify_configuration at `eps`. Status "SOLVED" with
// solutions, "NO_SOLUTION" (message: why) without. Throws std::invalid_argument when the case
// does not fit the instance (sizes; dim 3, or 2 for the all-planar cases; TDOA; every entry
// heard) or is not implemented.
Result solve_minimal(const Instance& instance, const MinimalCase& minimal_case, double eps);

}  // namespace tdoa
