// Minimal TDOA solvers for receivers and senders whose spans differ in dimension (Ask, Kuang &
// Astrom, "A unifying approach to minimal problems in collinear and planar TDOA sensor network
// self-calibration"). Convention: f_ij = |r_i - s_j| + o_j for receiver i and sender j, with f
// a distance (speed times arrival time) and o_j the unknown offset of sender j.
//
// Each solver is a free function named after its case: where the receivers and the senders lie
// and how many there are. It writes every real solution it finds to `solutions` (best first) and
// returns their number; bad or degenerate input returns 0 and, if `reason` is given, says why.
// docs/MINIMAL.md lists the cases and their status.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tdoa {

struct MinimalSolution {
  // The gauge: receivers in the plane z = 0 (on the x-axis when collinear), receiver 1 at the
  // origin, receiver 2 on the positive x-axis, receiver 3 at y >= 0. A sender's distance from
  // the receivers' plane is known, its side is not: heights are given >= 0.
  Eigen::MatrixXd receivers;  // 3 x k
  Eigen::MatrixXd senders;    // 3 x n
  Eigen::VectorXd offsets;    // n, units of f
  double max_residual = 0;    // max_ij |f_ij - |r_i - s_j| - o_j|, units of f
};

// Receivers in a plane, senders in space, 7 receivers and 4 senders: the offsets follow from
// the 20 cubic rank constraints treated as linear in their 20 monomials (one solution), then
// the planar TOA problem is solved linearly.
int tdoa_plane_receivers_space_senders_7r4s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason = nullptr);

// Receivers in a plane, senders in space, 6 receivers and 5 senders: 40 rank constraints, 6 of
// them independent, on 5 offsets; treated as linear in their 32 monomials they determine the
// offsets uniquely (the paper instead solves a minimal subset, with 10 solutions).
int tdoa_plane_receivers_space_senders_6r5s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason = nullptr);

// Receivers in a plane, senders on a line, 5 receivers and 3 senders: the 6 quadratic rank
// constraints on 3 offsets, linear in their monomials up to a one-parameter family that the
// monomials' consistency fixes. Each receiver's distance from the senders' line is known, not
// its side: the frame has the senders on the x-axis and every receiver at y >= 0.
int tdoa_plane_receivers_line_senders_5r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason = nullptr);

// Receivers in a plane, senders on a line, 4 and 4: 9 quadratic rank constraints on 4 offsets;
// treated as linear in their 11 monomials they leave a one-parameter family that the
// monomials' consistency fixes (the paper counts 5 solutions for its formulation).
int tdoa_plane_receivers_line_senders_4r4s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason = nullptr);

// Receivers in space, senders in a plane, 5 and 6 (also all in one plane): 40 cubic rank
// constraints on 6 offsets, linear in their 42 monomials up to one parameter. Each receiver's
// distance from the senders' plane is known, not its side: the senders are in z = 0 and every
// receiver at z >= 0.
int tdoa_space_receivers_plane_senders_5r6s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason = nullptr);

// Receivers on a line, senders in a plane, 4 and 3: the rank constraints with the distance
// equation det W = 0 (section 4.2), solved by the action matrix of a degree-6 elimination
// template: 6 complex solutions, as the paper counts. Each sender's side of the receivers' line
// is not observable: the receivers are on the x-axis and every sender at y >= 0.
int tdoa_line_receivers_plane_senders_4r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason = nullptr);

// Receivers on a line, senders in a plane, 5 and 2: no rank constraints (the compacted matrix
// is 4 x 1); the 4 distance equations (minors of W, degree 4 in the 2 offsets) solved by the null
// space of their degree-6 Macaulay matrix: 9 complex solutions (the paper counts 10 for its
// reference's formulation). Frame and mirror as for the (4, 3) case.
int tdoa_line_receivers_plane_senders_5r2s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason = nullptr);

// Receivers in a plane, senders on a line, 3 and 5: the rank constraints solved in closed form
// in two unknowns (offset 1 and the ratio of the receivers' rows), then the 4 distance equations
// (degree 8) by an action matrix: 13 complex solutions on random data (the paper counts 16 for
// its formulation). Frame and mirror as for the (5, 3) case.
int tdoa_plane_receivers_line_senders_3r5s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason = nullptr);

// Receivers in a plane, senders in space, 9 and 3: no rank constraints; the 28 distance
// equations (minors of W, degree 9 in the 3 offsets) by the action matrices of a degree-14
// elimination template: 75 complex solutions, as in the paper, of which typically 20 to 30 are
// real and about one reproduces the data. About a second per call. Frame and mirror as for
// the (7, 4) case.
int tdoa_plane_receivers_space_senders_9r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason = nullptr);

}  // namespace tdoa
