// Uses the installed library end to end: simulate, verify, and read an instance from text.
#include <tdoa/tdoa.h>

#include <iostream>

int main() {
  tdoa::SimulationOptions options;
  options.setup = tdoa::Setup::kRoom;
  options.uniform_noise = 1e-5;
  const tdoa::Simulation simulation = tdoa::simulate(options);
  const tdoa::VerifyReport report =
      tdoa::verify_configuration(simulation.instance, simulation.truth, *simulation.instance.eps);

  const tdoa::Instance parsed = tdoa::parse_instance_csv(tdoa::format_instance_csv(simulation.instance));
  const bool same = parsed.times.cwiseEqual(simulation.instance.times).count() ==
                    simulation.instance.times.size();
  // The search links oneTBB: this proves the package brings its dependencies along.
  tdoa::SimulationOptions disc;
  disc.signals = 20;
  const tdoa::Simulation planar = tdoa::simulate(disc);
  tdoa::SearchOptions search;
  search.width = 1e-2;
  const tdoa::SearchResult solved = tdoa::search_receivers(planar.instance, search);
  const bool found = solved.status == tdoa::SearchStatus::kUnique || solved.status == tdoa::SearchStatus::kAmbiguous;

  std::cout << "tdoa " << tdoa::version() << ": truth " << (report.pass ? "verified" : "FAILED")
            << ", max residual " << report.max_residual << ", csv round trip "
            << (same ? "exact" : "DIFFERS") << ", search " << tdoa::to_string(solved.status) << "\n";
  return report.pass && same && found ? 0 : 1;
}
