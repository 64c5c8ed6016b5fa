#!/usr/bin/env python3
"""Instructions and branch mispredictions of one control call, stage by stage.

    cargo build --release -p deconflict-eval --example decide_loop
    python3 scripts/call-stages.py [--bin PATH] METHOD K [K ...]

METHOD is a method of the `decide_loop` profiling example (law, scalar, prepared). Each K runs
the example under callgrind's branch simulator at 4 and at 2 passes over the bench's 4096
seeded lists; the difference divided by 2 * 4096 calls is the cost of one call, with the
lists' generation cancelled out. Stages are the out-of-line functions of the call (the AVX2
cone pass is a `#[target_feature]` function, never inlined into its caller; the scalar cone
pass is inlined, so under METHOD scalar it is part of "rest"). Instruction counts do not
depend on the machine's load; callgrind's branch simulator is a simple per-branch predictor,
so its mispredictions are a model of a real CPU's, not a measurement of one.
"""

import argparse
import os
import re
import subprocess
import tempfile

STAGES = [
    ("cone pass (cone_pass_avx2)", r"^deconflict::pseudo_angle::avx2::cone_pass_avx2$"),
    ("gammas: union search, exits (pseudo_angle_gammas, without atan2)",
     r"^deconflict::pseudo_angle::pseudo_angle_gammas$"),
    ("atan2 (libm, two per call in conflict or free)", r"^atan2$"),
    ("sin_cos of the own heading (libm; not under `prepared`)", r"^__sincos_fma$"),
]
# The whole call: the program's total, whose only other work (the lists' generation and
# the loop) the difference of the two runs cancels, bar one addition per call.
CALL = r"^PROGRAM TOTALS$"


def counts(binary, method, k, passes, directory):
    out = os.path.join(directory, f"{method}.{k}.{passes}.out")
    subprocess.run(
        ["valgrind", "--tool=callgrind", "--branch-sim=yes", f"--callgrind-out-file={out}",
         binary, method, str(k), str(passes)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    annotated = subprocess.run(
        ["callgrind_annotate", "--inclusive=yes", "--show=Ir,Bcm,Bim", out],
        capture_output=True, text=True, check=True).stdout
    rows = {}
    total = re.search(r"^\s*([\d,]+) \(100\.0%\)\s+([\d,]+) \(100\.0%\)\s+([\d,]+) \(100\.0%\)\s+PROGRAM TOTALS",
                      annotated, re.M)
    rows["PROGRAM TOTALS"] = (int(total.group(1).replace(",", "")),
                              int(total.group(2).replace(",", "")) + int(total.group(3).replace(",", "")))
    for line in annotated.splitlines():
        fields = re.sub(r"\([^)]*%\)", " ", line).split(None, 3)
        if len(fields) < 4 or not re.fullmatch(r"[\d,]+", fields[0]) or ":" not in fields[3]:
            continue
        # "file:function [object]": a function appears once per source file it has lines
        # from (inlined code); its own row, with the largest inclusive count, is the one
        # that counts.
        function = fields[3].split(":", 1)[1].split(" [")[0].strip()
        number = lambda x: 0 if x == "." else int(x.replace(",", ""))
        ir, conditional, indirect = (number(x) for x in fields[:3])
        old = rows.get(function, (0, 0))
        if ir > old[0]:
            rows[function] = (ir, conditional + indirect)
    return rows


def per_call(four, two, pattern):
    names = [n for n in four if re.search(pattern, n)]
    ir = sum(four[n][0] - two.get(n, (0, 0))[0] for n in names)
    missed = sum(four[n][1] - two.get(n, (0, 0))[1] for n in names)
    return ir / 8192, missed / 8192


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin", default="target/release/examples/decide_loop")
    parser.add_argument("method")
    parser.add_argument("k", nargs="+", type=int)
    args = parser.parse_args()
    print("| k | stage | Ir per call | mispredicts per call |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as directory:
        for k in args.k:
            four = counts(args.bin, args.method, k, 4, directory)
            two = counts(args.bin, args.method, k, 2, directory)
            whole = per_call(four, two, CALL)
            rest = list(whole)
            for label, pattern in STAGES:
                ir, missed = per_call(four, two, pattern)
                if label.startswith("gammas"):
                    # pseudo_angle_gammas includes its atan2 calls: report them apart.
                    atan = per_call(four, two, STAGES[2][1])
                    ir, missed = ir - atan[0], missed - atan[1]
                rest[0] -= ir
                rest[1] -= missed
                print(f"| {k} | {label} | {ir:.0f} | {missed:.1f} |")
            print(f"| {k} | rest: checks, F (eq. (27)), saturation, buffers | {rest[0]:.0f} | {rest[1]:.1f} |")
            print(f"| {k} | **whole call** ({args.method}) | **{whole[0]:.0f}** | **{whole[1]:.1f}** |")


if __name__ == "__main__":
    main()
