#!/usr/bin/env bash
# Runs every cargo-fuzz target of fuzz/ for SECONDS each (default 60), one after the other,
# and prints the executions of each. Needs `cargo install cargo-fuzz`; works on the stable
# toolchain through RUSTC_BOOTSTRAP=1 (the fuzz crate is outside the workspace, so the
# normal build stays plain stable). Corpora grow in fuzz/corpus/TARGET (not in git), seeded
# from the repository's own files; a crash is saved in fuzz/artifacts/TARGET and ends the
# script with its status.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(snapshot_csv scenario_toml campaign_toml controller)
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "error: cargo-fuzz is missing: cargo install cargo-fuzz" >&2
    exit 1
fi
export RUSTC_BOOTSTRAP=1
seeds() {
    case "$1" in
        snapshot_csv) echo fuzz/seeds/snapshot_csv ;;
        scenario_toml) echo scenarios scenarios/scale ;;
        campaign_toml) echo campaigns ;;
        controller) ;;
    esac
}
summary=()
for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    log="fuzz/corpus/$t.log"
    echo "== $t: ${seconds} s" >&2
    # -timeout: one input taking 10 s is a finding; -rss_limit_mb: the machine's share.
    # shellcheck disable=SC2046
    if ! (cd fuzz && cargo fuzz run --release "$t" "corpus/$t" $(for d in $(seeds "$t"); do echo "../$d"; done) -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1) 2>"$log"; then
        tail -n 40 "$log" >&2
        echo "error: $t failed (log: $log, artifacts: fuzz/artifacts/$t)" >&2
        exit 1
    fi
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
    rate=$(grep -o 'exec/s: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
    summary+=("$(printf '%-14s %12s executions in %s s (%s exec/s at the end), corpus %s inputs' \
        "$t" "$runs" "$seconds" "${rate:-?}" "$(find "fuzz/corpus/$t" -type f | wc -l)")")
done
printf '%s\n' "${summary[@]}"
