#!/usr/bin/env python3
"""How fast the control call could be if parts of it cost nothing: issue 16's bounds.

    cargo build --release -p deconflict-eval --example decide_loop
    cargo run --release -p deconflict-cli -- bench --json out/bench-1.json   # optional, repeat
    python3 scripts/control-bounds.py [--bench FILE] ... [K ...]

For each K (default 5 10 30) it counts one call of the law and of ORCA by stage
(`scripts/call-stages.py`) and the AVX2 cone pass's chunk loop by kind of instruction
(`scripts/instr-profile.py --other`), then prints the call's instructions under four
assumptions, each with ORCA's instructions divided by them:

- now: the call as it is;
- A: everything outside the chunk loop and libm costs nothing (the conflict search, the
  checks, F, the buffers and the cone pass's per-call set-up);
- B: A, and the chunk loop keeps only its arithmetic (adds, multiplies, divisions, square
  roots, compares, logic, blends) and its loads, stores and shuffles: its spills, broadcasts
  and scalar bookkeeping cost nothing too;
- C: only the arithmetic of the chunks and libm, which the output bits fix;
- needed (with `--bench`): the instructions the call may have for issue 16's target at the
  law's measured rate, and how much of its glue (now minus C) that leaves out.

With `--bench` (JSON files of `deconflict bench --json`, one per `--bench`, medians taken
over them; a file may also hold several runs, as docs/bench-issue16-round5.json does) it also
converts each bound into time at the law's own measured rate (instructions per ns of the
whole call) and divides ORCA's measured time by it: the speed-up over ORCA that bound would
give on this machine, against issue 16's target. The rate is an assumption (fewer
instructions of the same mix); the instruction ratios are not. Counts do not depend on the
machine's load; the whole run takes about 15 s under callgrind.
"""

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys

TARGETS = {5: 1.5, 10: 2.5, 30: 4.0}
HERE = os.path.dirname(os.path.abspath(__file__))
BINARY = "target/release/examples/decide_loop"


def stages(method, ks):
    """{k: {stage label prefix: Ir per call}} from call-stages.py."""
    out = subprocess.run([sys.executable, os.path.join(HERE, "call-stages.py"), method,
                          *map(str, ks)], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        cells = [c.replace("*", "").strip() for c in line.strip("|").split("|")]
        if len(cells) == 4 and cells[0].isdigit():
            table.setdefault(int(cells[0]), {})[cells[1].split(" (")[0]] = float(cells[2])
    return table


def chunk_loop(k):
    """(arithmetic, layout, glue) instructions of one pass of the chunk loop at k."""
    chunks = math.ceil(k / 4)
    out = subprocess.run([sys.executable, os.path.join(HERE, "instr-profile.py"), "--other",
                          "cone_pass_avx2", "--", BINARY, "law", str(k), "2"],
                         capture_output=True, text=True, check=True).stdout
    header = None
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0] == "runs per call":
            header = cells
        elif header and len(cells) == len(header) and re.fullmatch(r"[\d.]+", cells[0]):
            if abs(float(cells[0]) - chunks) < 0.005:
                row = dict(zip(header, cells))
                n = {key: int(row[key]) for key in header[3:]}
                arithmetic = n["arithmetic"] + n["compare"] + n["logic"] + n["blend"]
                layout = n["memory"] + n["shuffle"]
                glue = n["spill"] + n["broadcast"] + n["scalar"]
                return arithmetic, layout, glue
    raise SystemExit(f"k = {k}: no group of instructions runs {chunks} times per call:\n{out}")


def bench_runs(document):
    """The bench runs in one JSON file: a `deconflict bench --json` output, or an object
    whose list values hold such outputs (as docs/bench-issue16-round5.json does)."""
    if "control" in document:
        return [document]
    return [run for value in document.values() if isinstance(value, list)
            for run in value if isinstance(run, dict) and "control" in run]


def bench_medians(files):
    """{k: (law ns, ORCA ns)}: medians over the bench runs in the JSON files."""
    runs = [run for f in files for run in bench_runs(json.load(open(f)))]
    if not runs:
        raise SystemExit(f"no `deconflict bench --json` run in {files}")
    medians = {}
    for k in TARGETS:
        law = [c["deconflict_ns_per_vehicle"] for r in runs for c in r["control"] if c["k"] == k]
        orca = [c["orca_ns_per_vehicle"] for r in runs for c in r["control"] if c["k"] == k]
        if law:
            medians[k] = (statistics.median(law), statistics.median(orca))
    return medians


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", action="append", default=[], metavar="FILE",
                        help="a `deconflict bench --json` output (repeat for more runs)")
    parser.add_argument("k", nargs="*", type=int, default=[5, 10, 30])
    args = parser.parse_args()
    if not os.path.exists(BINARY):
        raise SystemExit(f"{BINARY} is missing: cargo build --release -p deconflict-eval "
                         "--example decide_loop")
    law, orca = stages("law", args.k), stages("orca", args.k)
    times = bench_medians(args.bench) if args.bench else {}
    print("| k | chunk loop: arithmetic + loads/stores/shuffles + other, per chunk |"
          " bound | law Ir per call | ORCA Ir / law Ir | ORCA ns / law ns at the law's rate"
          " | target |")
    print("|---|---|---|---:|---:|---:|---:|")
    for k in args.k:
        s = law[k]
        whole = s["whole call"]
        libm = s["atan2"] + s["sin_cos of the own heading"]
        arithmetic, layout, glue = chunk_loop(k)
        chunks = math.ceil(k / 4)
        loop = chunks * (arithmetic + layout + glue)
        bounds = [
            ("now", whole),
            ("A", libm + loop),
            ("B", libm + chunks * (arithmetic + layout)),
            ("C", libm + chunks * arithmetic),
        ]
        orca_ir = orca[k]["whole call"]
        for name, ir in bounds:
            speed = ""
            if k in times:
                law_ns, orca_ns = times[k]
                rate = whole / law_ns
                speed = f"{orca_ns / (ir / rate):.2f}×"
            print(f"| {k} | {arithmetic} + {layout} + {glue} | {name} | {ir:.0f} |"
                  f" {orca_ir / ir:.2f}× | {speed} | {TARGETS.get(k, float('nan'))}× |")
        if k in times and k in TARGETS:
            law_ns, orca_ns = times[k]
            needed = orca_ns / TARGETS[k] * whole / law_ns
            cut = (whole - needed) / (whole - bounds[-1][1])
            print(f"| {k} | | needed: {cut:.0%} of the glue out | {needed:.0f} |"
                  f" {orca_ir / needed:.2f}× | {TARGETS[k]:.2f}× | {TARGETS[k]}× |")


if __name__ == "__main__":
    main()
