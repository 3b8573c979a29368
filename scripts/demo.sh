#!/usr/bin/env bash
# README command (a): install what is needed, build (Release) and run the main job on a bundled
# example. Until the search exists the main job is a round trip: check a bundled instance, verify
# its truth, then simulate a fresh instance and verify that.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DTDOA_BUILD_TESTS=OFF >/dev/null
cmake --build build/release -j2
tdoa=build/release/apps/tdoa

echo
echo "== tdoa check data/room.csv"
"$tdoa" check data/room.csv
echo
echo "== tdoa verify data/room.csv data/room.truth.json"
"$tdoa" verify data/room.csv data/room.truth.json
echo
out=$(mktemp -d)
echo "== tdoa simulate --setup unit-disc -n 4 -m 20 --uniform-noise 5e-4 -o $out/disc"
"$tdoa" simulate --setup unit-disc -n 4 -m 20 --uniform-noise 5e-4 -o "$out/disc"
echo
echo "== tdoa verify $out/disc.csv $out/disc.truth.json"
"$tdoa" verify "$out/disc.csv" "$out/disc.truth.json"
rm -rf "$out"
