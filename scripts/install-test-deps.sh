#!/usr/bin/env bash
# What the test stages of scripts/test.sh need beyond the Rust toolchain, installed when
# missing (each step is a quick no-op when it is already there). Called by scripts/test.sh and
# by .ci/run; safe to run by hand.
#   - rustfmt and clippy (rustup components);
#   - Debian's Chromium for the browser tests of replay.html (never a downloaded browser);
#   - a Python virtual environment (DECONFLICT_VENV, default target/py-venv) with maturin (the
#     package's build backend), numpy, pandas and pytest from PyPI.
# The browser tests' npm packages come from their lockfile (`npm ci` in scripts/test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

rustup component add rustfmt clippy >/dev/null 2>&1 || true

if [ ! -x /usr/bin/chromium ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi

venv="${DECONFLICT_VENV:-target/py-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.5,<2" numpy pandas pytest
