// Synthetic instances with ground truth, for the setups of the papers in ../shared/papers and a
// room-scale setup. Deterministic for a given seed on every platform (own distributions over
// std::mt19937_64).
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/instance.h>
#include <tdoa/instance_io.h>

#include <cstdint>
#include <optional>
#include <string>

namespace tdoa {

enum class Setup {
  // Schindelhauer & Wendeberg, section IV: receivers and sources uniform in the unit disc,
  // speed 1, times in seconds. Extent 2.
  kUnitDisc,
  // Ask, Kuang & Astrom, section 6.1: sensors in [0,1]^D, the receivers in the first
  // receiver_dim coordinates (rest zero), the senders in the first sender_dim, with dimensions
  // differing by one (line/plane, plane/space, space/plane, plane/line). Speed 1.
  kLowDimension,
  // Kuang, Ask, Burgess & Astrom: receivers at the corners of a regular tetrahedron of edge 1
  // (a triangle in 2-D), more receivers uniform in the unit cube; sources uniform on a sphere of
  // radius `distance` around the tetrahedron's centre. Speed 1; emission times are shifted so
  // that arrival times stay near [0, 1] whatever the distance.
  kFarField,
  // A room of 8 x 6 x 3 m (8 x 6 in 2-D): receivers and sources uniform in it, speed 343 m/s,
  // one signal every 0.5 s, times in seconds.
  kRoom,
  // A compact array in the unit-disc scene: receivers uniform in the disc (ball) of radius 1/4
  // about the centre, so within aperture 1/2 of each other, sources uniform in the unit disc;
  // speed 1, extent and diameter 2, aperture 0.5. (Many of the unit disc's slowest searches are
  // of such arrays; SEARCH.md, "Aperture".)
  kArray,
};

// Corners of a regular simplex with edge 1 (dim x (dim + 1); dim 2 or 3, else
// std::invalid_argument): the triangle (0,0), (1,0),
// (1/2, sqrt(3)/2), or the tetrahedron on alternate corners of a cube of side 1/sqrt(2). The
// far-field setup's first receivers.
Eigen::MatrixXd regular_simplex(int dim);

const char* to_string(Setup setup);         // "unit-disc", "low-dimension", "far-field", "room", "array"
std::optional<Setup> parse_setup(const std::string& name);

struct SimulationOptions {
  Setup setup = Setup::kUnitDisc;
  int receivers = 0;          // 0: the setup's default (4; 6 in the room)
  int signals = 0;            // 0: the setup's default (20; 6 far-field; 12 in the room)
  std::uint64_t seed = 1;
  int dim = 0;                // 0: the setup's default (2; 3 for room and far field)
  int receiver_dim = 0;       // low-dimension setup only; 0: dim - 1
  int sender_dim = 0;         // low-dimension setup only; 0: dim
  double distance = 100.0;    // far field: radius of the sources' sphere
  bool toa = false;           // write times of flight (known emission times)

  // Timing errors, in the instance's time unit (seconds in every setup).
  double uniform_noise = 0.0;     // uniform in [-h, +h]
  double gaussian_noise = 0.0;    // sigma
  double outlier_fraction = 0.0;  // share of heard entries that become outliers
  double outlier_size = 0.0;      // outlier magnitude: uniform in [size/2, size], random sign
  double missing_fraction = 0.0;  // share of entries dropped; every signal keeps >= 3 (or n)

  // The tolerance written to the instance. Default: h + tiny for uniform noise, 5 sigma + tiny
  // for Gaussian noise, tiny for exact data, where tiny covers the rounding of the written times.
  // Outliers are never covered.
  std::optional<double> eps;

  // Empty when valid, else the reason.
  std::string validate() const;
};

struct Simulation {
  Instance instance;
  Configuration truth;        // the simulation's own frame
};

// Throws std::invalid_argument when the options are invalid (see validate()).
Simulation simulate(const SimulationOptions& options);

// Writes the instance and its truth, both or neither: each goes to a temporary file first, and
// only when both are complete are they renamed into place. Throws OutputError on failure.
void write_simulation(const Simulation& simulation, const std::string& instance_path,
                      const std::string& truth_path);

}  // namespace tdoa
