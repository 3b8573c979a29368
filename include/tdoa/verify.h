// Independent check that a configuration explains an instance within a tolerance.
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/instance.h>
#include <tdoa/result.h>

namespace tdoa {

struct VerifyReport {
  bool pass = false;         // every heard entry within eps
  // max |t_ij - u_j - |M_i - S_j|/c| plus a bound on the rounding of its computation (a few ulps
  // of the magnitudes involved), time units: an upper bound on the true residual.
  double max_residual = 0;
  int worst_receiver = -1;   // where max_residual occurs (-1: nothing heard)
  int worst_signal = -1;
  int entries_checked = 0;
  int violations = 0;        // entries with residual > eps
};

// Checks |t_ij - u_j - |M_i - S_j| / c| <= eps for every heard entry, with c the instance's
// speed per time unit, counting the rounding of the computation against the residual (so that
// huge coordinates, where distances lose their fractional digits, cannot pass by cancellation). In TOA mode the emission times are known to be zero (the times are times
// of flight) and the configuration's emission times are ignored. The configuration must match
// the instance's counts and dimension (std::invalid_argument otherwise).
VerifyReport verify_configuration(const Instance& instance, const Configuration& configuration,
                                  double eps);

// The far-field model of a solution: |t_ij - (z_i . n_j + C_j) / c| <= eps for every heard
// entry. It checks the plane-wave approximation, which sources at a finite distance violate by
// about (array size)^2 / (2 distance).
VerifyReport verify_far_field(const Instance& instance, const Eigen::MatrixXd& receivers,
                              const FarFieldModel& model, double eps);

// Whichever of the two a solution calls for.
VerifyReport verify_solution(const Instance& instance, const Solution& solution, double eps);

// The residual of one entry: t_ij - u_j - |M_i - S_j| / c (signed, time units).
double entry_residual(const Instance& instance, const Configuration& configuration, int receiver,
                      int signal);

}  // namespace tdoa
