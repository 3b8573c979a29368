// Readable summaries on stdout, shared by the commands.
#pragma once

#include <tdoa/instance.h>
#include <tdoa/verify.h>

#include <string>

namespace tdoa::cli {

// Shortest round-trip text for exact values; %.3g for figures people read.
std::string exact(double value);
std::string figure(double value);

// Name, counts, units, tolerance, extent: what `check` prints and other commands start with.
std::string describe_instance(const Instance& instance);

// "max residual 1.2e-10 s at receiver 'r3', signal 's7' (80 entries)"
std::string describe_residual(const Instance& instance, const VerifyReport& report);

}  // namespace tdoa::cli
