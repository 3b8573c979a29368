#include <tdoa/minimal_cases.h>
#include <tdoa/verify.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <tdoa/configuration.h>

namespace tdoa {

const std::vector<MinimalCase>& minimal_cases() {
  static const std::vector<MinimalCase> cases = {
      {"tdoa_plane_receivers_space_senders_9r3s", 2, 3, 9, 3, 75, tdoa_plane_receivers_space_senders_9r3s,
       "distance equations (minors of W) by an action matrix, degree-14 template (75 complex solutions)"},
      {"tdoa_plane_receivers_space_senders_7r4s", 2, 3, 7, 4, 1, tdoa_plane_receivers_space_senders_7r4s,
       "rank constraints linear in their monomials"},
      {"tdoa_plane_receivers_space_senders_6r5s", 2, 3, 6, 5, 10, tdoa_plane_receivers_space_senders_6r5s,
       "overdetermined rank constraints, linear in their monomials: one solution (the paper's minimal subset has 10)"},
      {"tdoa_plane_receivers_plane_senders_7r4s", 2, 2, 7, 4, 1, tdoa_plane_receivers_space_senders_7r4s,
       "all in one plane: the (7,4) solver, senders' heights 0"},
      {"tdoa_line_receivers_plane_senders_5r2s", 1, 2, 5, 2, 10, tdoa_line_receivers_plane_senders_5r2s,
       "the distance equations (minors of W), degree-6 Macaulay null space (9 complex solutions)"},
      {"tdoa_line_receivers_plane_senders_4r3s", 1, 2, 4, 3, 6, tdoa_line_receivers_plane_senders_4r3s,
       "rank constraints and the distance equation by an action matrix, degree-6 template (6 complex solutions)"},
      {"tdoa_space_receivers_plane_senders_5r6s", 3, 2, 5, 6, 5, tdoa_space_receivers_plane_senders_5r6s,
       "rank constraints, linear in their monomials up to one parameter (the paper counts 5 solutions)"},
      {"tdoa_plane_receivers_plane_senders_5r6s", 2, 2, 5, 6, 5, tdoa_space_receivers_plane_senders_5r6s,
       "all in one plane: the (5,6) solver, receivers' heights 0"},
      {"tdoa_space_receivers_plane_senders_4r9s", 3, 2, 4, 9, 0, {}, "unsolved (also in the paper)"},
      {"tdoa_plane_receivers_line_senders_5r3s", 2, 1, 5, 3, 1, tdoa_plane_receivers_line_senders_5r3s,
       "rank constraints, linear in their monomials up to one parameter"},
      {"tdoa_plane_receivers_line_senders_4r4s", 2, 1, 4, 4, 5, tdoa_plane_receivers_line_senders_4r4s,
       "rank constraints, linear in their monomials up to one parameter (the paper counts 5 solutions)"},
      {"tdoa_plane_receivers_line_senders_3r5s", 2, 1, 3, 5, 16, tdoa_plane_receivers_line_senders_3r5s,
       "rank constraints in closed form, distance equations by an action matrix (13 complex solutions)"},
  };
  return cases;
}

const MinimalCase* find_minimal_case(int receiver_dim, int sender_dim, int receivers, int senders) {
  for (const MinimalCase& c : minimal_cases()) {
    if (c.receiver_dim == receiver_dim && c.sender_dim == sender_dim && c.receivers == receivers &&
        c.senders == senders) {
      return &c;
    }
  }
  return nullptr;
}

const MinimalCase* find_minimal_case(const std::string& name) {
  for (const MinimalCase& c : minimal_cases()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Result solve_minimal(const Instance& instance, const MinimalCase& minimal_case, double eps) {
  const auto started = std::chrono::steady_clock::now();
  if (!minimal_case.solver) throw std::invalid_argument(minimal_case.name + ": " + minimal_case.note);
  if (instance.num_receivers() != minimal_case.receivers || instance.num_signals() != minimal_case.senders) {
    throw std::invalid_argument(minimal_case.name + " needs " + std::to_string(minimal_case.receivers) +
                                " receivers and " + std::to_string(minimal_case.senders) + " senders, the instance has " +
                                std::to_string(instance.num_receivers()) + " and " +
                                std::to_string(instance.num_signals()));
  }
  const bool planar = minimal_case.receiver_dim <= 2 && minimal_case.sender_dim <= 2;
  if (instance.dim != 3 && !(instance.dim == 2 && planar)) {
    throw std::invalid_argument(minimal_case.name + " works in 3-D (dim: 3)");
  }
  if (instance.mode != Mode::kTdoa) throw std::invalid_argument("the minimal solvers are for TDOA data (unknown emission times)");
  if (!instance.times.allFinite()) throw std::invalid_argument("the minimal solvers need every receiver to hear every signal");

  const double c = instance.speed_per_time_unit();
  std::vector<MinimalSolution> found;
  std::string reason;
  minimal_case.solver(c * instance.times, &found, &reason);

  Result result;
  result.method = minimal_case.name;
  result.dim = instance.dim;
  result.length_unit = instance.length_unit;
  result.time_unit = to_string(instance.time_unit);
  result.eps = eps;
  for (const MinimalSolution& s : found) {
    Solution solution;
    solution.configuration.receivers = s.receivers.topRows(instance.dim);
    solution.configuration.sources = s.senders.topRows(instance.dim);
    solution.configuration.emission_times = s.offsets / c;
    const VerifyReport report = verify_configuration(instance, solution.configuration, eps);
    solution.max_residual = report.max_residual;
    solution.verified = report.pass;
    solution.configuration = to_gauge_frame(solution.configuration);
    if (minimal_case.sender_dim > minimal_case.receiver_dim) {
      solution.note = "each sender's side of the receivers' " + std::string(minimal_case.receiver_dim == 1 ? "line" : "plane") +
                      " is not observable (its mirror image explains the data as well)";
    } else if (minimal_case.receiver_dim > minimal_case.sender_dim) {
      solution.note = "each receiver's side of the senders' " + std::string(minimal_case.sender_dim == 1 ? "line" : "plane") +
                      " is not observable (its mirror image explains the data as well)";
    }
    result.solutions.push_back(std::move(solution));
  }
  std::stable_sort(result.solutions.begin(), result.solutions.end(),
                   [](const Solution& a, const Solution& b) { return a.max_residual < b.max_residual; });
  result.status = result.solutions.empty() ? "NO_SOLUTION" : "SOLVED";
  result.message = result.solutions.empty() ? reason
                                            : std::to_string(result.solutions.size()) + " real solution" +
                                                  (result.solutions.size() == 1 ? "" : "s");
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace tdoa
