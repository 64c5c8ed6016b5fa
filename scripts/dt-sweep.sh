#!/usr/bin/env bash
# The discrete-time margin measured (docs/guarantees.md): worst separation loss and loss count
# against the control step Δt and ε of eq. (27), for both theorems' encounter families, with and
# without --dt-margin. Prints one Markdown table on stdout.
#
#   bash scripts/dt-sweep.sh [COUNT] [OUT]      (default 1000 encounters per cell, out/dt-sweep)
#
# Uses the release binary (built if missing). Each cell is an `encounters` run: seeded and
# deterministic, so the table is reproducible bit for bit.
set -euo pipefail
count="${1:-1000}"
out="${2:-out/dt-sweep}"
cd "$(dirname "$0")/.."
bin="${CARGO_TARGET_DIR:-target}/release/deconflict"
[ -x "$bin" ] || cargo build --release -p deconflict-cli >&2
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
echo "| theorem | eps (rad) | dt (s) | dt / (eps/(4 u_max)) | dt margin | encounters | losses | losses under the monitor's premises | closest approach | worst loss |"
echo "|---:|---:|---:|---:|:---:|---:|---:|---:|---:|---:|"
for theorem in 2 1; do
  for eps in 0.05 0.1 0.2; do
    for dt in 0.01 0.025 0.05 0.1 0.2; do
      for margin in "" "--dt-margin"; do
        dir="$out/t$theorem-eps$eps-dt$dt${margin:+-margin}"
        "$bin" --quiet encounters --theorem "$theorem" --count "$count" --dt "$dt" --eps "$eps" \
          $margin --out "$dir" >/dev/null
        j="$dir/encounters.json"
        ratio=$(python3 -c "print(f'{$dt / ($eps / 4):.2f}')")
        printf '| %s | %s | %s | %s | %s | %s | %s | %s | %.6f | %.6f |\n' "$theorem" "$eps" "$dt" \
          "$ratio" "${margin:+yes}" "$(field "$j" count)" "$(field "$j" losses)" \
          "$(field "$j" losses_premise_at_start)" "$(field "$j" min_separation)" \
          "$(field "$j" worst_loss)"
      done
    done
  done
done
