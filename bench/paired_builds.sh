#!/usr/bin/env bash
# Two builds compared in one batch (a refactoring's "no slower" check): per round, both builds
# in alternating order run bench/running_services.sh on the same config and split: one
# in-process run (its wall time) and SUBMISSIONS submissions to services already running (the
# last one's episodes/s, every scan loaded). Prints each round, then the medians and the
# ratio B / A of each.
#
#   bench/paired_builds.sh BIN_A BIN_B [OUT_DIR] [CONFIG] [ROUNDS] [SUBMISSIONS]
set -euo pipefail
a=$1
b=$2
out=${3:-out/bench-paired}
config=${4:-configs/local.yaml}
rounds=${5:-5}
submissions=${6:-2}
here=$(dirname "$0")
mkdir -p "$out"
: >"$out/samples"
for r in $(seq 1 "$rounds"); do
  order="A B"
  [ $((r % 2)) = 0 ] && order="B A"
  for which in $order; do
    bin=$a
    [ "$which" = B ] && bin=$b
    log="$out/$which-$r.log"
    "$here/running_services.sh" "$bin" "$out/run-$which" "$config" "$submissions" >"$log" 2>&1 ||
      { echo "round $r build $which failed (not identical to in-process?):" >&2; tail -5 "$log" >&2; exit 1; }
    wall=$(grep -o 'in-process: timing (in-process): wall [0-9.]*' "$log" | grep -o '[0-9.]*$')
    rate=$(grep -o '^submission [0-9]*: [0-9.]* episodes/s' "$log" | tail -1 | grep -o '[0-9.]* episodes' | cut -d' ' -f1)
    echo "round $r build $which: in-process wall $wall s, running services $rate episodes/s"
    echo "$which $wall $rate" >>"$out/samples"
  done
done
python3 - "$out/samples" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
med = {w: (statistics.median(float(r[1]) for r in rows if r[0] == w),
           statistics.median(float(r[2]) for r in rows if r[0] == w)) for w in "AB"}
for w in "AB":
    print(f"median {w}: in-process wall {med[w][0]:.2f} s, running services {med[w][1]:.0f} episodes/s")
print(f"B / A: in-process wall {med['B'][0] / med['A'][0]:.3f}, running-services throughput {med['B'][1] / med['A'][1]:.3f}")
PY
