#!/usr/bin/env bash
# Everything CI tests, in one command: the README's test command, and what `.ci/run` calls.
# Each stage installs what it needs on a fresh machine (and skips the install when it is there).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

rustup component add rustfmt clippy >/dev/null 2>&1 || true
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace

# --- The CLI's optional `mcap` feature (issue 14) -----------------------------------------------
# With it: clippy and the CLI's tests (the MCAP read back). Without it (the default build):
# `run --mcap` says how to get it, and nothing is written.
cargo clippy -p deconflict-cli --features mcap --all-targets -- -D warnings
cargo test -p deconflict-cli --features mcap
nomcap="$(mktemp -d)"
trap 'rm -rf "$nomcap"' EXIT
if cargo run -q -p deconflict-cli -- run scenarios/head_on.toml \
    --out "$nomcap/out" --mcap "$nomcap/run.mcap" >"$nomcap/log" 2>&1; then
    echo "run --mcap succeeded without the mcap feature" >&2; exit 1
fi
grep -q 'built without the `mcap` feature.*--features mcap' "$nomcap/log" \
    || { cat "$nomcap/log" >&2; exit 1; }
test ! -e "$nomcap/out" && test ! -e "$nomcap/run.mcap"
