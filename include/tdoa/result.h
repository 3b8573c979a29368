// The result of any method, as written to result files (schema: docs/RESULT.md).
#pragma once

#include <tdoa/configuration.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tdoa {

// Status strings shared by the searches. Algebraic solvers add their own (docs/RESULT.md).
namespace status {
inline constexpr const char* kUnique = "UNIQUE";          // exactly one cluster of solutions
inline constexpr const char* kAmbiguous = "AMBIGUOUS";    // several clusters, all listed
inline constexpr const char* kInfeasible = "INFEASIBLE";  // proven: nothing explains the data
inline constexpr const char* kIncomplete = "INCOMPLETE";  // a limit stopped the search
inline constexpr const char* kTruth = "TRUTH";            // a simulated ground truth
}  // namespace status

// Axis-aligned box of a search's variables (Result::box_variables names them).
struct Box {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

// Far-field solutions (tdoa farfield): the sources are too far away to place; each signal has a
// unit direction of propagation n_j (from the source towards the receivers) and an offset C_j,
// with c t_ij = z_i . n_j + C_j. The configuration then has receivers only.
struct FarFieldModel {
  Eigen::MatrixXd directions;  // dim x m, unit
  Eigen::VectorXd offsets;     // m, length units
};

struct Solution {
  Configuration configuration;        // gauge frame, length units of the instance
  double max_residual = 0.0;          // max |t_ij - u_j - |M_i - S_j|/c| over heard entries
                                      // (far field: max |t_ij - (z_i . n_j + C_j)/c|)
  bool verified = false;              // max_residual <= eps, checked by verify_solution
  std::optional<Box> box;             // searches: the enclosure of this solution's cluster
  std::int64_t box_count = 0;         // searches: how many boxes the cluster has
  std::vector<Box> boxes;             // searches with --boxes: every box of the cluster
  std::optional<FarFieldModel> far_field;  // far-field solutions: in place of sources and times
  std::string note;                   // what this solution assumes or leaves undetermined
};

struct Stats {
  std::int64_t nodes = 0;
  double seconds = 0.0;
  int threads = 1;
  // Searches whose cells were narrowed (default strategy, TDOA receivers): "persistent" or
  // "backing-off" (SearchOptions::narrowing as resolved); empty otherwise.
  std::string narrowing;
};

// `tdoa solve --eps auto`: the certified bracket of the smallest eps that explains the data.
struct EpsBracket {
  double eps_lo = 0;    // a search proved INFEASIBLE at this eps (0: none did)
  double eps_hi = 0;    // a configuration verified with this max residual (0: none)
  bool closed = false;  // eps_hi - eps_lo within the relative gap asked for
  int searches = 0;
};

struct Result {
  std::string method;                 // "search", "simulate", a solver's name, ...
  std::string status;                 // see namespace status
  std::string message;                // one line for people, may be empty
  int dim = 2;
  std::string length_unit = "m";
  std::string time_unit = "s";
  std::optional<double> eps;          // the tolerance the result was computed for
  std::optional<double> extent;       // searches: sources and receivers within it of ...
  int extent_receiver = 1;            // ... this receiver (1-based)
  std::optional<double> diameter;     // searches: every two points within it, if one was used
  std::optional<double> aperture;     // searches: every two receivers within it, if one was used
  std::vector<Solution> solutions;    // best first
  std::vector<Box> open;              // INCOMPLETE searches: the cells not yet decided
  std::vector<std::string> box_variables;  // searches: the coordinates of every box, in order
  std::optional<EpsBracket> eps_auto;  // --eps auto: the bracket; `eps` is then the eps of the
                                       // search whose representative gave eps_hi
  Stats stats;
};

}  // namespace tdoa
