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
