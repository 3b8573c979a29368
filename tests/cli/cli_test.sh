#!/usr/bin/env bash
# End-to-end tests of the tdoa tool as a user runs it: exit codes, messages, outputs.
# Usage: cli_test.sh TDOA_BINARY DATA_DIR BAD_INPUT_DIR
set -u
tdoa=$1 data=$2 bad=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0

# expect CODE PATTERN -- COMMAND...: exit code CODE and PATTERN (grep -E) in stdout+stderr.
expect() {
  local code=$1 pattern=$2
  shift 3
  local out status
  out=$("$@" 2>&1)
  status=$?
  if [ "$status" -ne "$code" ] || ! grep -Eq -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $status (want $code), output:"
    echo "$out" | sed 's/^/    /'
    echo "    (wanted /$pattern/)"
    failed=$((failed + 1))
  else
    passed=$((passed + 1))
  fi
}

# check FILE: its content must be absent.
expect_absent() {
  if [ -e "$1" ]; then
    echo "FAIL: $1 exists after a failed command"
    failed=$((failed + 1))
  else
    passed=$((passed + 1))
  fi
}

# Usage errors: exit 2.
expect 2 "A subcommand is required|subcommand" -- "$tdoa"
expect 2 "frobnicate" -- "$tdoa" frobnicate
expect 2 "instance is required" -- "$tdoa" check
expect 2 "setup" -- "$tdoa" simulate --setup nowhere -o "$work/x"
expect 2 "at least 3 receivers" -- "$tdoa" simulate -n 2 -o "$work/x"
printf 's,a,b,c\n1,0,0,0\n2,0,0,0\n' >"$work/no_eps.csv"
printf '{"format": "tdoa-truth", "dim": 2, "receivers": [[0,0],[1,0],[0,1]], "sources": [[0,0],[0,0]], "emission_times": [0,0]}' >"$work/t.json"
expect 2 "states no eps; give --eps" -- "$tdoa" verify "$work/no_eps.csv" "$work/t.json"
expect 0 "Usage|usage" -- "$tdoa" --help
expect 0 "^[0-9]+\.[0-9]+\.[0-9]+" -- "$tdoa" --version

# Bad input: exit 3, with file, line, column and reason.
expect 3 "ragged.csv:3:6: row has 3 cells but the header has 4" -- "$tdoa" check "$bad/ragged.csv"
expect 3 "not_a_number.csv:2:5: time of 'b': 'abc' is not a number" -- "$tdoa" check "$bad/not_a_number.csv"
expect 3 "infinite.csv:2:5: time of 'b': 'inf' is not finite" -- "$tdoa" check "$bad/infinite.csv"
expect 3 "negative_speed.csv:1:3: speed must be positive" -- "$tdoa" check "$bad/negative_speed.csv"
expect 3 "zero_speed.csv:1:3: speed must be positive" -- "$tdoa" check "$bad/zero_speed.csv"
expect 3 "duplicate_receiver.csv:1:7: duplicate receiver name 'a'" -- "$tdoa" check "$bad/duplicate_receiver.csv"
expect 3 "unknown_key.csv:1:3: unknown metadata key 'sped'; did you mean 'speed'\?" -- "$tdoa" check "$bad/unknown_key.csv"
expect 3 "few_receivers.csv: too few receivers: 2; every method needs at least 3" -- "$tdoa" check "$bad/few_receivers.csv"
expect 3 "few_signals.csv: too few signals: 1; every method needs at least 2" -- "$tdoa" check "$bad/few_signals.csv"
expect 3 "heard_once.csv:3:1: signal '2' is heard by 1 receiver" -- "$tdoa" check "$bad/heard_once.csv"
expect 3 "beyond_aperture.csv:4:5: time difference 0.5 s between 'a' and 'b' is larger than aperture 0.3 allows" -- "$tdoa" check "$bad/beyond_aperture.csv"
expect 3 "beyond_extent.csv:4:5: time difference 0.5 s between 'a' and 'b' is larger than extent 1 allows" -- "$tdoa" check "$bad/beyond_extent.csv"
expect 3 "syntax.json:3:33: invalid JSON" -- "$tdoa" check "$bad/syntax.json"
expect 3 "missing.csv: cannot open" -- "$tdoa" check "$work/missing.csv"

# No partial output on any failure.
expect 3 "cannot write" -- "$tdoa" simulate -o "$work/no/such/folder/x"
expect_absent "$work/no"
expect 3 "ragged.csv:3:6" -- "$tdoa" convert "$bad/ragged.csv" "$work/converted.json"
expect_absent "$work/converted.json"

# The bundled examples are valid, and their truths explain them.
for f in "$data"/*.csv; do
  expect 0 "valid instance" -- "$tdoa" check "$f"
done
expect 0 "^PASS" -- "$tdoa" verify "$data/room.csv" "$data/room.truth.json"
expect 0 "^PASS" -- "$tdoa" verify "$data/unit-disc.csv" "$data/unit-disc.truth.json"

# simulate -> verify on every setup, exact and noisy, CSV and JSON; compare truth with itself.
for setup in unit-disc low-dimension far-field room; do
  for noise in "" "--uniform-noise 1e-4" "--gaussian-noise 1e-4 --missing 0.2 -n 6"; do
    for format in csv json; do
      # shellcheck disable=SC2086
      expect 0 "truth .*within eps" -- "$tdoa" simulate --setup "$setup" $noise --format "$format" -o "$work/s"
      expect 0 "^PASS: max residual" -- "$tdoa" verify "$work/s.$format" "$work/s.truth.json"
    done
  done
done
expect 0 "receivers rms [0-9.e-]+ max [0-9.e-]+ m" -- "$tdoa" compare "$work/s.truth.json" "$work/s.truth.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/s.truth.json" "$work/s.truth.json" --max-error 1e-9
expect 0 "wrote" -- "$tdoa" convert "$work/s.json" "$work/s2.csv"
expect 0 "^PASS" -- "$tdoa" verify "$work/s2.csv" "$work/s.truth.json"

# A truth that does not explain the data: exit 6.
expect 0 "NOT within eps" -- "$tdoa" simulate --setup room --outliers 0.2 --outlier-size 0.01 -o "$work/o"
expect 6 "^FAIL: max residual" -- "$tdoa" verify "$work/o.csv" "$work/o.truth.json"
expect 0 "^PASS" -- "$tdoa" verify "$work/o.csv" "$work/o.truth.json" --eps 0.011
# A truth of another instance: exit 3 with the reason.
expect 0 "wrote" -- "$tdoa" simulate -n 5 -o "$work/five"
expect 0 "wrote" -- "$tdoa" simulate -n 4 -o "$work/four"
expect 3 "five.truth.json: at /receivers: has 5 receivers but the instance has 4" -- "$tdoa" verify "$work/four.csv" "$work/five.truth.json"

# The certified search on the bundled example: unique, verified, and it matches the truth.
expect 0 "^UNIQUE: one cluster" -- "$tdoa" solve "$data/unit-disc.csv" --width 1e-3 -q -o "$work/solved.json"
expect 0 "^PASS" -- "$tdoa" verify "$data/unit-disc.csv" "$work/solved.json"
# Narrowing makes a fine width cheap: exact data certified to 1e-7 with the verified solution.
expect 0 "^UNIQUE: one cluster" -- "$tdoa" solve "$data/unit-disc.csv" --eps 1e-9 --width 1e-7 --max-nodes 200000 -q
expect 0 "^UNIQUE: one cluster" -- "$tdoa" solve "$data/unit-disc.csv" --width 1e-3 --no-narrow -q
expect 0 "^UNIQUE: one cluster" -- "$tdoa" solve "$data/unit-disc.csv" --width 1e-3 --no-smear -q
# Clusters whose representatives fail at width 1e-3 (in the instance's own receiver order) are
# searched again finer and excluded.
expect 0 "wrote" -- "$tdoa" simulate -m 5 --seed 5004 -o "$work/m5"
expect 0 "^UNIQUE: one cluster; 4 unverified cluster.s. searched again down to width 0.000125, 4 excluded" -- \
  "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 --extent 2 -q --keep-order --narrowing backing-off
expect 0 "^AMBIGUOUS: 5 cluster.s.; 4 representative.s. not verified" -- \
  "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 --extent 2 -q --no-resolve --keep-order --narrowing backing-off
# By default these nearly exact, exactly determined data are narrowed persistently (said so), and
# no cluster is left to search again.
expect 0 "narrowing every small cell: nearly exact data .* 0 degrees of freedom" -- \
  "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 --extent 2 --keep-order
expect 0 "^UNIQUE: one cluster$" -- "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 --extent 2 -q --keep-order
expect 0 "^UNIQUE: one cluster$" -- "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 --extent 2 -q --keep-order --narrow-persistently
expect 2 "--narrowing: sometimes not in" -- "$tdoa" solve "$work/m5.csv" --narrowing sometimes
expect 2 "excludes" -- "$tdoa" solve "$work/m5.csv" --narrowing persistent --narrow-persistently
# With the file's diameter (every point within 2 of every other) receiver 3 goes to the origin
# (receivers 2 and 3 are closest) and the extent is measured from it; the receivers are still
# reported with receiver 1 at the origin. Without extent and diameter the default extent is
# measured from it too; an extent alone is about receiver 1: the instance's order.
expect 0 "boxes in the gauge of receiver 3 at the origin, 1 on the x-axis, 2 above it, the diameter as extent from receiver 3" -- \
  "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 -q -o "$work/m5.solved.json"
expect 0 "extent 2 .the diameter." -- "$tdoa" solve "$work/m5.csv" --eps 1e-9 --width 1e-3 -q
expect 0 "^PASS" -- "$tdoa" verify "$work/m5.csv" "$work/m5.solved.json" --eps 1e-9
expect 0 '"extent_receiver": 3' -- cat "$work/m5.solved.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m5.solved.json" "$work/m5.truth.json" --max-error 1e-6
grep -v -e '^# extent' -e '^# diameter' "$work/m5.csv" >"$work/m5-free.csv"
expect 0 "boxes in the gauge of receiver 3 at the origin, 1 on the x-axis, 2 above it, the default extent from receiver 3" -- \
  "$tdoa" solve "$work/m5-free.csv" --eps 1e-9 --width 1e-3 -q
expect 5 "the diameter as extent from receiver 3" -- \
  "$tdoa" solve "$work/m5-free.csv" --eps 1e-9 --width 1e-3 --diameter 2 -q --max-nodes 1
expect 2 "diameter" -- "$tdoa" solve "$work/m5-free.csv" --diameter -1
# A compact array (the file's aperture 0.5: every two receivers within it): stated by check and
# solve, kept in the result file; --aperture overrides it; the paper strategy says it uses none.
"$tdoa" simulate --setup array -m 12 --seed 4 -o "$work/array" >/dev/null
expect 0 "aperture  0.5 m" -- "$tdoa" check "$work/array.csv"
expect 0 "extent 2 .the diameter., aperture 0.5, width 0.001" -- \
  "$tdoa" solve "$work/array.csv" --width 1e-3 -q -o "$work/array.solved.json"
expect 0 '"aperture": 0.5' -- cat "$work/array.solved.json"
expect 0 "^PASS: best receiver max error" -- \
  "$tdoa" compare "$work/array.solved.json" "$work/array.truth.json" --max-error 1e-6
expect 0 "aperture 0.7, width" -- "$tdoa" solve "$work/array.csv" --width 1e-2 -q --aperture 0.7
expect 5 "aperture 0.7 .not used: the paper strategy knows none." -- \
  "$tdoa" solve "$work/array.csv" --width 1e-2 -q --aperture 0.7 --strategy paper --max-nodes 1
expect 2 "--aperture: must be a positive finite number, not '-1'" -- "$tdoa" solve "$work/array.csv" --aperture -1
expect 2 "--threads: must be a finite number not below zero, not 'x'" -- "$tdoa" solve "$work/array.csv" --threads x
grep -v '^# diameter' "$work/m5.csv" >"$work/m5-extent.csv"
if "$tdoa" solve "$work/m5-extent.csv" --eps 1e-9 --width 1e-3 -q --max-nodes 1 2>&1 | grep -q "gauge of receiver"; then
  echo "FAIL: a search with the file's extent reordered the receivers"
  failed=$((failed + 1))
else
  passed=$((passed + 1))
fi
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/solved.json" "$data/unit-disc.truth.json" --max-error 1e-6
expect 5 "^INCOMPLETE: stopped by the node limit \\(500 nodes\\)" -- "$tdoa" solve "$data/unit-disc.csv" --max-nodes 500 -q -o "$work/partial.json"
expect 0 '"status": "INCOMPLETE"' -- cat "$work/partial.json"
# A stopped search names the bounds the user could add (the file has a diameter, no aperture).
expect 5 "^hint: a bound you know can shorten the search a lot: --aperture A if every two receivers lie within A" -- \
  "$tdoa" solve "$data/unit-disc.csv" --max-nodes 500 -q
if "$tdoa" solve "$data/unit-disc.csv" --max-nodes 500 -q 2>&1 | grep -q -- "--diameter D"; then
  echo "FAIL: the hint names a bound the file already gives"
  failed=$((failed + 1))
else
  passed=$((passed + 1))
fi
# ... with the best configuration it found so far, as the last solution with a note saying so.
expect 0 '"note": "best so far' -- cat "$work/partial.json"
# eps auto on exact data: verified at rounding level, and nothing below it can be proven: exit 5.
expect 5 "^eps auto: NOT bracketed: at eps [0-9.e-]* the search neither excluded nor verified" -- \
  "$tdoa" solve "$data/unit-disc.csv" --eps auto --width 1e-3 -q
# ... and says which search the solution and its clusters come from (not a search at eps_hi).
expect 5 "^  the solution below: the representative that set that bound, found by the search at eps 1e-09 s" -- \
  "$tdoa" solve "$data/unit-disc.csv" --eps auto --width 1e-3 -q
# eps auto on jittered data writes its bracket with the result (exit 0 if closed, 5 if a limit
# left it wider; either way eps_lo < eps_hi, both proven).
expect 0 "wrote" -- "$tdoa" simulate -m 8 --seed 8001 --uniform-noise 5e-4 -o "$work/jitter8"
"$tdoa" solve "$work/jitter8.csv" --eps auto --max-seconds 20 -q -o "$work/auto.json" >/dev/null 2>&1
status=$?
if { [ "$status" -eq 0 ] || [ "$status" -eq 5 ]; } &&
   python3 -c 'import json, sys; b = json.load(open(sys.argv[1]))["eps_auto"]; sys.exit(not (0 < b["eps_lo"] < b["eps_hi"] and b["searches"] > 2))' "$work/auto.json"; then
  passed=$((passed + 1))
else
  echo "FAIL: eps auto -o: exit $status, or no bracket in $work/auto.json"
  failed=$((failed + 1))
fi
expect 0 "wrote" -- "$tdoa" simulate -m 12 --seed 5 -o "$work/twelve"
awk -F, 'BEGIN { OFS = "," } $1 == "s4" { $3 = $3 + 0.5 } { print }' "$work/twelve.csv" >"$work/broken.csv"
expect 4 "^INFEASIBLE: proven" -- "$tdoa" solve "$work/broken.csv" --eps 1e-3 --width 1e-2 -q -o "$work/none.json"
expect 0 '"solutions": \[\]' -- cat "$work/none.json"
expect 2 "works in the plane" -- "$tdoa" solve "$data/room.csv" -q
expect 2 "eps takes a number" -- "$tdoa" solve "$data/unit-disc.csv" --eps fast -q

# The sender side: TOA with 8 receivers and 4 signals; auto picks the senders and says why.
expect 0 "side senders \\(5 dimensions\\), chosen automatically: receivers would search 13 dimensions" -- "$tdoa" solve "$data/toa-few-signals.csv" -q -o "$work/toa.json"
expect 0 '"box_variables"' -- cat "$work/toa.json"
expect 0 "^PASS" -- "$tdoa" verify "$data/toa-few-signals.csv" "$work/toa.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/toa.json" "$data/toa-few-signals.truth.json" --max-error 1e-6
expect 0 "^UNIQUE: one cluster" -- "$tdoa" solve "$data/toa-few-signals.csv" --side receivers -q
expect 2 "side: .* not in" -- "$tdoa" solve "$data/toa-few-signals.csv" --side both -q
expect 0 "wrote" -- "$tdoa" simulate -m 2 -o "$work/two"
expect 2 "the sender side needs at least 3 signals" -- "$tdoa" solve "$work/two.csv" --side senders -q

# Far field (Kuang et al.): the bundled example, its failure modes, and bad input.
ff=$(dirname "$bad")/farfield
expect 0 "^status SOLVED: solved; refined by Levenberg-Marquardt" -- "$tdoa" farfield "$data/far-field.csv" -o "$work/ff.json"
expect 0 '"directions": \[' -- cat "$work/ff.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/ff.json" "$data/far-field.truth.json" --max-error 1e-3
# Sources at distance 1000 bend the plane waves by about 1e-4: the far-field model misses eps.
expect 6 "solution 1 \(far-field model\): FAIL" -- "$tdoa" verify "$data/far-field.csv" "$work/ff.json"
expect 0 "^PASS" -- "$tdoa" verify "$data/far-field.csv" "$work/ff.json" --eps 1e-4
expect 0 "refined by alternating optimization" -- "$tdoa" farfield "$data/far-field.csv" --refine alternating
expect 0 "^status SOLVED: solved$" -- "$tdoa" farfield "$data/far-field.csv" --refine none --reduction first-receiver
# The near-field refinement started from it explains the data within eps.
expect 0 "solution 1 \(near field\): verified" -- "$tdoa" farfield "$data/far-field.csv" --near-field 1000 -o "$work/ffn.json"
expect 6 "solution 1: pass, max residual" -- "$tdoa" verify "$data/far-field.csv" "$work/ffn.json"
expect 4 "^status RANK_DEFICIENT: the data have rank 2 < 3" -- "$tdoa" farfield "$ff/planar_receivers.csv" -o "$work/ffp.json"
expect 0 "receivers lie on a common plane" -- cat "$work/ffp.json"
expect 4 "^status TOO_FEW_DATA: .*need at least 6" -- "$tdoa" farfield "$data/plane-receivers.csv"
awk -F, 'BEGIN { OFS = "," } $1 == "s3" { $3 = "" } { print }' "$data/far-field.csv" >"$work/ff_missing.csv"
expect 3 "ff_missing.csv:11:[0-9]+: signal 's3' is not heard by receiver 'r2'; the far-field factorization needs every receiver" -- "$tdoa" farfield "$work/ff_missing.csv" -o "$work/ffm.json"
expect_absent "$work/ffm.json"
expect 2 "refine" -- "$tdoa" farfield "$data/far-field.csv" --refine newton
# The plane: 3 receivers and 3 signals are its minimal case.
expect 0 "wrote" -- "$tdoa" simulate --setup far-field --dim 2 -n 3 -m 3 --distance 1e6 -o "$work/ff2"
expect 0 "^status SOLVED: minimal case solved" -- "$tdoa" farfield "$work/ff2.csv" --refine none -o "$work/ff2.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/ff2.json" "$work/ff2.truth.json" --max-error 1e-5

# Minimal solvers (Ask, Kuang & Astrom): the bundled plane-receivers example is case (7, 4).
expect 0 "^status SOLVED: 1 real solution" -- "$tdoa" minimal "$data/plane-receivers.csv" -o "$work/min.json"
expect 0 "^PASS" -- "$tdoa" verify "$data/plane-receivers.csv" "$work/min.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/min.json" "$data/plane-receivers.truth.json" --max-error 1e-9
expect 0 "tdoa_plane_receivers_space_senders_6r5s" -- "$tdoa" minimal --list
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 2 --sender-dim 3 -n 6 -m 5 --seed 2 -o "$work/m65"
expect 0 "^status SOLVED" -- "$tdoa" minimal "$work/m65.csv" -o "$work/m65.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m65.json" "$work/m65.truth.json" --max-error 1e-8
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 2 --sender-dim 1 -n 5 -m 3 --seed 2 -o "$work/m53"
expect 0 "tdoa_plane_receivers_line_senders_5r3s" -- "$tdoa" minimal "$work/m53.csv" -o "$work/m53.json"
expect 0 "^PASS" -- "$tdoa" verify "$work/m53.csv" "$work/m53.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m53.json" "$work/m53.truth.json" --max-error 1e-8
# (Seed 2 puts the 4 receivers within 0.14 of each other: ill-conditioned, 5e-6 from the truth at
# residual 2e-12; seed 3 is a typical instance.)
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 1 --sender-dim 2 -n 4 -m 3 --seed 3 -o "$work/m43"
expect 0 "^status SOLVED" -- "$tdoa" minimal "$work/m43.csv" -o "$work/m43.json"
expect 0 "^PASS" -- "$tdoa" verify "$work/m43.csv" "$work/m43.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m43.json" "$work/m43.truth.json" --max-error 1e-6
# The cases solved with the distance equations: several real solutions, the truth among them.
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 2 --sender-dim 3 -n 9 -m 3 --seed 3 -o "$work/m93"
expect 0 "tdoa_plane_receivers_space_senders_9r3s" -- "$tdoa" minimal "$work/m93.csv" -o "$work/m93.json"
expect 0 "^PASS" -- "$tdoa" verify "$work/m93.csv" "$work/m93.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m93.json" "$work/m93.truth.json" --max-error 1e-6
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 2 --sender-dim 1 -n 3 -m 5 --seed 3 -o "$work/m35"
expect 0 "tdoa_plane_receivers_line_senders_3r5s" -- "$tdoa" minimal "$work/m35.csv" -o "$work/m35.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m35.json" "$work/m35.truth.json" --max-error 1e-6
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 1 --sender-dim 2 -n 5 -m 2 --seed 3 -o "$work/m52"
expect 0 "tdoa_line_receivers_plane_senders_5r2s" -- "$tdoa" minimal "$work/m52.csv" -o "$work/m52.json"
expect 0 "^PASS: best receiver max error" -- "$tdoa" compare "$work/m52.json" "$work/m52.truth.json" --max-error 1e-6
# (4,9) is open: said so, with its own exit status.
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 3 --sender-dim 2 -n 4 -m 9 --seed 3 -o "$work/m49"
expect 4 "NOT_IMPLEMENTED" -- "$tdoa" minimal "$work/m49.csv"
expect 2 "needs 9 receivers and 3 senders, the instance has 6 and 5" -- "$tdoa" minimal "$work/m65.csv" --case tdoa_plane_receivers_space_senders_9r3s
expect 2 "needs 6 receivers and 5 senders, the instance has 7 and 4" -- "$tdoa" minimal "$data/plane-receivers.csv" --case tdoa_plane_receivers_space_senders_6r5s
expect 0 "wrote" -- "$tdoa" simulate --setup low-dimension --receiver-dim 2 --sender-dim 3 -n 8 -m 4 --seed 2 -o "$work/m84"
expect 2 "no minimal case has receivers spanning 2-D, senders 3-D, 8 receivers and 4 senders" -- "$tdoa" minimal "$work/m84.csv"
expect 2 "unknown case" -- "$tdoa" minimal "$data/plane-receivers.csv" --case p3p
expect 3 "states no receiver_dim" -- "$tdoa" minimal "$data/unit-disc.csv"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
