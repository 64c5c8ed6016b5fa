#!/usr/bin/env bash
# Everything CI tests, in one command: the README's test command, and what `.ci/run` calls.
# Each stage installs what it needs on a fresh machine (and skips the install when it is there).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

bash scripts/install-test-deps.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace

# --- API documentation: broken intra-doc links fail (RUSTDOCFLAGS="-D warnings"), and no
# cross-crate link may come out as literal text (`[deconflict::Controller]`) ---
bash scripts/doc.sh
doc_dir="${CARGO_TARGET_DIR:-target}/doc"
if grep -rlE '\[<code>[^<]*</code>\]' "$doc_dir"/deconflict*/; then
    echo "error: the files above show an intra-doc link as literal text" >&2
    exit 1
fi

# --- Python package (issue 13): built and installed in the venv of install-test-deps.sh as a
# user would (`pip install ./crates/deconflict-py`, here without build isolation since maturin
# is already in the environment); its tests compare against the release `deconflict` command.
venv="${DECONFLICT_VENV:-target/py-venv}"
python="$(cd "$venv" && pwd)/bin/python"
# maturin's build hook runs the `maturin` of the environment: put its bin first on PATH.
export PATH="$(dirname "$python"):$PATH"
"$python" -m pip install --quiet --disable-pip-version-check --no-build-isolation \
    ./crates/deconflict-py
cargo build --release -p deconflict-cli
target_dir="$(cd "${CARGO_TARGET_DIR:-target}" && pwd)"
release_bin="$target_dir/release/deconflict"
(cd crates/deconflict-py && DECONFLICT_BIN="$release_bin" "$python" -m pytest -q tests)

# ---- Browser tests of replay.html (tests/browser/, headless Chromium) --------------------
# Debian's chromium (from install-test-deps.sh) and the lockfile's npm packages; the tests
# themselves take well under a minute. The binary is the release build of the Python stage
# (one build profile fewer on disk than a debug build would add).
(cd tests/browser && npm ci --no-audit --no-fund && DECONFLICT="$release_bin" npm test)
# ---- end of the browser tests ------------------------------------------------------------

# --- The CLI's optional `mcap` feature (issue 14) -----------------------------------------------
# With it: clippy and the CLI's tests (the MCAP read back). Without it (the default build):
# `run --mcap` says how to get it, and nothing is written.
cargo clippy -p deconflict-cli --features mcap --all-targets -- -D warnings
cargo test -p deconflict-cli --features mcap
nomcap="$(mktemp -d)"
trap 'rm -rf "$nomcap"' EXIT
if "$release_bin" run scenarios/head_on.toml \
    --out "$nomcap/out" --mcap "$nomcap/run.mcap" >"$nomcap/log" 2>&1; then
    echo "run --mcap succeeded without the mcap feature" >&2; exit 1
fi
grep -q 'built without the `mcap` feature.*--features mcap' "$nomcap/log" \
    || { cat "$nomcap/log" >&2; exit 1; }
test ! -e "$nomcap/out" && test ! -e "$nomcap/run.mcap"
