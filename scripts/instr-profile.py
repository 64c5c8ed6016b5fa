#!/usr/bin/env python3
"""One function's machine instructions with how often each ran per call, under callgrind.

    python3 scripts/instr-profile.py [--list] FUNCTION -- COMMAND [ARGS ...]

FUNCTION is a substring of the (demangled) function name, e.g. `cone_pass_avx2`,
`pseudo_angle_gammas`, `neighbours_of`. COMMAND runs under callgrind with per-instruction
counts; the function's disassembly (objdump) is annotated with each instruction's
executions divided by the function's calls (executions of its first instruction).
Instructions that run the same number of times per call are one loop body (or straight
code, at 1.00), so the summary groups them by that number: how many instructions each
group has, how many it executes per call, and their kinds (vector arithmetic, compares,
logic, blends, and the rest: loads, stores, shuffles, spills, scalar code). `--other` splits
the rest into spills and reloads (an operand on the stack pointer), broadcasts, shuffles,
other memory moves (loads and stores of vector or scalar registers) and scalar code
(integer arithmetic, addressing, branches, conditional moves). `--list` also prints every
executed instruction. Counts are instructions, not time; they do not depend on
the machine's load. Needs valgrind and objdump (binutils).

The figures of docs/performance.md (a‴) come from:
    cone_pass_avx2 -- target/release/examples/decide_loop law 10 2     (the chunk loop: 3.00)
    pseudo_angle_gammas -- target/release/examples/steps 1000 1 2 all-to-all   (the passes)
    neighbours_of -- target/release/examples/steps 20000 1 2           (the candidate loops)
"""

import argparse
import collections
import os
import re
import subprocess
import tempfile

KINDS = [
    ("arithmetic", r"^v?(add|sub|mul|div|sqrt|max|min|hadd)[sp]d$"),
    ("compare", r"^v?cmp\w*[sp]d$|^v?u?comisd$"),
    ("logic", r"^v?(and|andn|or|xor)p[sd]$"),
    ("blend", r"^v?blendv?pd$"),
]
# `--other`: the rest by what it does, tested in this order.
OTHER = [
    ("spill", None),  # any instruction with a stack-pointer operand
    ("broadcast", r"^vp?broadcast"),
    ("shuffle", r"^vp?(unpck|unpckl|unpckh|punpck|insert|extract|perm|shuf)|^vmovddup$"),
    ("memory", None),  # any other move with a memory operand
    ("scalar", None),  # the rest
]


def other_kind(mnemonic, operands):
    if "(%rsp" in operands:
        return "spill"
    for name, pattern in OTHER[1:3]:
        if re.match(pattern, mnemonic):
            return name
    if "mov" in mnemonic and "(" in operands:
        return "memory"
    return "scalar"


def kind(mnemonic):
    for name, pattern in KINDS:
        if re.match(pattern, mnemonic):
            return name
    return "other"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="print every executed instruction")
    parser.add_argument("--other", action="store_true",
                        help="split the 'other' column: spill, broadcast, shuffle, memory, scalar")
    parser.add_argument("function")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no COMMAND after --")
    binary = command[0]
    with tempfile.TemporaryDirectory() as directory:
        out = os.path.join(directory, "callgrind.out")
        subprocess.run(
            ["valgrind", "--tool=callgrind", "--dump-instr=yes", "--compress-pos=no",
             "--compress-strings=no", f"--callgrind-out-file={out}", *command],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        cost = collections.Counter()
        current, after_calls = None, False
        with open(out) as profile:
            for line in profile:
                if line.startswith("fn="):
                    current = line[3:].strip()
                elif line.startswith("calls="):
                    after_calls = True  # the next cost line is the callee's, inclusive
                elif line.startswith("0x"):
                    if after_calls:
                        after_calls = False
                    elif current and args.function in current:
                        fields = line.split()
                        cost[int(fields[0], 16)] += int(fields[2])
    if not cost:
        raise SystemExit(f"no instructions of a function matching {args.function!r} ran")
    symbols = subprocess.run(["nm", "-C", binary], capture_output=True, text=True,
                             check=True).stdout
    starts = [int(l.split()[0], 16) for l in symbols.splitlines()
              if args.function in l and len(l.split()) >= 3 and int(l.split()[0], 16) in cost]
    entry = min(starts) if starts else min(cost)
    calls = cost[entry]
    low, high = min(cost), max(cost)
    disassembly = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", "-C", f"--start-address={low:#x}",
         f"--stop-address={high + 16:#x}", binary],
        capture_output=True, text=True, check=True).stdout
    groups = collections.defaultdict(collections.Counter)
    listing = []
    for line in disassembly.splitlines():
        match = re.match(r"\s*([0-9a-f]+):\s+(\S+)(.*)", line)
        if not match or int(match.group(1), 16) not in cost:
            continue
        per_call = cost[int(match.group(1), 16)] / calls
        mnemonic = match.group(2)
        k = kind(mnemonic)
        if k == "other" and args.other:
            k = other_kind(mnemonic, match.group(3))
        groups[round(per_call, 2)][k] += 1
        listing.append(f"{per_call:9.2f}  {mnemonic}{match.group(3)}")
    if args.list:
        print("\n".join(listing))
    total = sum(cost.values()) / calls
    print(f"{args.function}: {calls} calls, {total:.1f} instructions per call")
    columns = [k for k, _ in KINDS] + ([k for k, _ in OTHER] if args.other else ["other"])
    print("| runs per call | instructions | executed per call | " + " | ".join(columns) + " |")
    print("|---:|---:|---:|" + "---:|" * len(columns))
    for runs in sorted(groups, reverse=True):
        kinds = groups[runs]
        count = sum(kinds.values())
        if runs * count < 0.01 * total:
            continue
        print(f"| {runs:.2f} | {count} | {runs * count:.1f} | " +
              " | ".join(str(kinds[k]) for k in columns) + " |")
    print("(groups under 1 % of the call's instructions left out)")


if __name__ == "__main__":
    main()
