#!/usr/bin/env bash
# README command (b), and what CI runs: install, build with warnings as errors, run the whole
# test suite, then build and run it again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/install-deps.sh
jobs=${TDOA_JOBS:-2}
# ccache keys on paths: relative ones let fresh clones in other folders share the cache.
export CCACHE_BASEDIR="$PWD"


cmake -S . -B build/test -G Ninja -DCMAKE_BUILD_TYPE=Release -DTDOA_WERROR=ON -DTDOA_BUILD_TESTS=ON
cmake --build build/test -j"$jobs"
ctest --test-dir build/test --output-on-failure -j"$jobs"

cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTDOA_WERROR=ON \
  -DTDOA_BUILD_TESTS=ON -DTDOA_SANITIZE=ON
cmake --build build/sanitize -j"$jobs"
# Sanitized code runs several times slower: fewer soundness instances with more time each.
TDOA_SOUNDNESS_INSTANCES=6 TDOA_SOUNDNESS_SECONDS=15 \
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j"$jobs"
