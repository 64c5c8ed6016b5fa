#!/usr/bin/env bash
# Instructions per vehicle (or per pair, all-to-all) of one full simulation step, under
# callgrind: the `steps` profiling example at 3 steps minus the same at 1 step, over 2
# steps, so that building the world cancels out. Instruction counts do not depend on the
# machine's load (docs/performance.md (b′), (a‴)).
#
#   cargo build --release -p deconflict-eval --example steps
#   bash scripts/step-ir.sh [--bin PATH] N [all-to-all] [no-control]
#
# Prints instructions per vehicle and step, and with all-to-all per pair as well.
set -euo pipefail
bin="${CARGO_TARGET_DIR:-target}/release/examples/steps"
if [[ "${1:-}" == "--bin" ]]; then
    bin=$2
    shift 2
fi
n=${1:?usage: step-ir.sh [--bin PATH] N [all-to-all] [no-control]}
shift
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
total() {
    local steps=$1
    shift
    valgrind --tool=callgrind --callgrind-out-file="$dir/out.$steps" "$bin" "$n" 1 "$steps" \
        "$@" >/dev/null 2>&1
    grep -E "^(summary|totals):" "$dir/out.$steps" | head -1 | awk '{print $2}'
}
three=$(total 3 "$@")
one=$(total 1 "$@")
pairs=0
[[ " $* " == *" all-to-all "* ]] && pairs=1
awk -v a="$three" -v b="$one" -v n="$n" -v pairs="$pairs" 'BEGIN {
    v = (a - b) / 2 / n
    printf "instructions per vehicle and step: %.1f\n", v
    if (pairs) printf "per pair (N - 1 pairs per vehicle): %.1f\n", v / (n - 1)
}'
