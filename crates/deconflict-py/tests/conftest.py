"""Shared fixtures: the repository root and the `deconflict` command the Python results are
compared with (DECONFLICT_BIN, else target/release/deconflict, built if missing)."""

import csv
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("DECONFLICT_BIN") or str(ROOT / "target" / "release" / "deconflict")
    if not os.path.exists(path):
        subprocess.run(
            ["cargo", "build", "--release", "-p", "deconflict-cli"], cwd=ROOT, check=True
        )

    def run(*args, check=True):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"deconflict {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


def write_snapshot(path, states):
    """A snapshot CSV (id,x,y,heading,speed) whose floats read back to the same bits."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "x", "y", "heading", "speed"])
        for i, (x, y, h, v) in enumerate(states):
            w.writerow([i, repr(float(x)), repr(float(y)), repr(float(h)), repr(float(v))])


def read_bands_csv(text):
    """`deconflict bands` output as a list of dicts with floats and band lists."""
    rows = []
    lines = text.strip().splitlines()
    assert lines[0] == "id,in_conflict,gamma_plus,gamma_minus,u,bands"
    for line in lines[1:]:
        i, conflict, gp, gm, u, bands = line.split(",")
        rows.append(
            {
                "id": int(i),
                "in_conflict": conflict == "true",
                "gamma_plus": float(gp),
                "gamma_minus": float(gm),
                "u": float(u),
                "bands": [tuple(map(float, b.split(":"))) for b in bands.split(";") if b],
            }
        )
    return rows
