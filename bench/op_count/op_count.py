#!/usr/bin/env python3
"""Executed instructions per x^(t) and V^2(t) evaluation, by kind (issue 4).

usage: op_count.py PATH/TO/rcubic-op-count

Runs the binary under callgrind (--dump-instr=yes) with N = 0 and N = 20000 evaluations,
disassembles it with objdump, and prints per-evaluation counts: all instructions, double
additions/subtractions, multiplications, divisions, square roots (a packed two-lane
instruction counts as 2 flops), and the flop total. The difference of the two runs removes
set-up cost; the loop's own overhead (one add per iteration) stays in, about 1 flop.
Needs valgrind and objdump on PATH.
"""
import collections
import os
import re
import subprocess
import sys
import tempfile

N = 20000


def disassembly(binary):
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], check=True,
                         capture_output=True, text=True).stdout
    table = {}
    for line in out.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)", line)
        if m:
            table[int(m.group(1), 16)] = m.group(2)
    return table


def executed(binary, n, which, tmp):
    path = os.path.join(tmp, f"cg.{which}.{n}")
    subprocess.run(["valgrind", "--tool=callgrind", "--dump-instr=yes", "--compress-pos=no",
                    "--compress-strings=no", f"--callgrind-out-file={path}", binary, str(n),
                    which], check=True, capture_output=True)
    counts = collections.Counter()
    obj, skip = None, False
    name = os.path.basename(binary)
    for line in open(path):
        if line.startswith("ob="):
            obj = line.strip()
        if line.startswith("calls="):
            skip = True  # the next cost line is the call's inclusive cost
            continue
        m = re.match(r"^0x([0-9a-f]+)\s+\d+\s+(\d+)", line)
        if m:
            if skip:
                skip = False
                continue
            if obj is None or name in obj:
                counts[int(m.group(1), 16)] += int(m.group(2))
    return counts


def classify(dis, counts):
    kinds = collections.Counter()
    for addr, n in counts.items():
        ins = dis.get(addr, "?")
        kinds["instructions"] += n
        m = re.match(r"v?(add|sub|mul|div|sqrt)([sp])d$", ins)
        if m:
            op = "add/sub" if m.group(1) in ("add", "sub") else m.group(1)
            lanes = 2 if m.group(2) == "p" else 1
            kinds[op] += lanes * n
            kinds["flops"] += lanes * n
        elif re.match(r"v?f(n?)m(add|sub)", ins):
            kinds["flops"] += 2 * n
    return kinds


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    binary = sys.argv[1]
    dis = disassembly(binary)
    with tempfile.TemporaryDirectory() as tmp:
        for which, label in (("x", "x^(t)"), ("V2", "V^2(t)")):
            base = classify(dis, executed(binary, 0, which, tmp))
            full = classify(dis, executed(binary, N, which, tmp))
            per = {k: (full[k] - base[k]) / N for k in full}
            print(f"{label}: " + ", ".join(f"{k} {per.get(k, 0):.1f}" for k in
                                           ("instructions", "flops", "add/sub", "mul", "div",
                                            "sqrt")))


if __name__ == "__main__":
    main()
