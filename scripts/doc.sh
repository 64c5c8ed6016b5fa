#!/usr/bin/env bash
# The workspace's API documentation with working cross-crate links, opened on the core law:
#   bash scripts/doc.sh          # build target/doc (or $CARGO_TARGET_DIR/doc)
#   bash scripts/doc.sh --open   # and open the `deconflict` crate's page
#
# Why a script: rustdoc links `[deconflict::Controller]` in another crate's docs only if the
# `deconflict` pages already exist when that crate is documented; `cargo doc --no-deps` runs
# the crates in parallel, in no fixed order, and the links of a crate documented too early
# come out as literal text (without a warning). So each crate is documented after the ones it
# depends on, into a fresh doc directory. Warnings (a broken intra-doc link) are errors.
set -euo pipefail
cd "$(dirname "$0")/.."
export RUSTDOCFLAGS="${RUSTDOCFLAGS:--D warnings}"
cargo clean --doc >/dev/null 2>&1 || true
for crate in deconflict deconflict-sim deconflict-baselines deconflict-eval deconflict-plot; do
    cargo doc --no-deps -p "$crate"
done
if [[ "${1:-}" == "--open" ]]; then
    cargo doc --no-deps -p deconflict --open
fi
