#!/usr/bin/env bash
# README command (a): install what is needed, build (Release) and run the main job on a bundled
# example: the certified search on data/unit-disc.csv (Schindelhauer & Wendeberg's setup), then
# an independent check of its result and a comparison with the ground truth.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DTDOA_BUILD_TESTS=OFF >/dev/null
cmake --build build/release -j2
tdoa=build/release/apps/tdoa
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo
echo "== tdoa solve data/unit-disc.csv --width 1e-3 -o result.json"
"$tdoa" solve data/unit-disc.csv --width 1e-3 -o "$out/result.json"
echo
echo "== tdoa verify data/unit-disc.csv result.json"
"$tdoa" verify data/unit-disc.csv "$out/result.json"
echo
echo "== tdoa compare result.json data/unit-disc.truth.json"
"$tdoa" compare "$out/result.json" data/unit-disc.truth.json
