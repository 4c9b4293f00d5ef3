#!/usr/bin/env python3
"""Work-precision diagram and summary table from rcubic-bench's JSON output.

usage: work_precision.py bench.json OUT_PREFIX

Writes OUT_PREFIX.png (gnuplot: cost per evaluation against max error, log-log, one curve per
method and case; attitude errors on the left, velocity errors on the right) and OUT_PREFIX.md
(medians and the closed-form speed-up ratios at matched accuracy). Only the standard library
is used; gnuplot must be on PATH.
"""
import json
import os
import re
import subprocess
import sys
from collections import defaultdict


def load(path):
    with open(path) as f:
        data = json.load(f)
    rows = []
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        rows.append(b)
    return data.get("context", {}), rows


def per_eval_ns(b):
    """Cost of one evaluation: items_per_second counts evaluated outputs where it is set."""
    unit = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    if b.get("items_per_second"):
        return 1e9 / b["items_per_second"]
    return b["cpu_time"] * unit


def classify(b):
    """(panel, curve, case) for a row, or None. panel is 'x' (attitude) or 'V' (velocity)."""
    name = b.get("run_name", b["name"])
    label = b.get("label", "")
    case = label.split()[0] if label else ""
    if name.startswith("BM_xhat/"):
        return [("x", "x^ (Theorem 4)", case, b["max_error"])]
    if name.startswith("BM_V1/"):
        return [("V", "V^1 (Theorem 2)", case, b["max_error"])]
    if name.startswith("BM_V2/"):
        return [("V", "V^2 (Theorem 3)", case, b["max_error"])]
    m = re.match(r"BM_cvode_single_time/case:\d+/rtol_exp:(\d+)/bdf:(\d)", name)
    if m:
        method = "BDF" if m.group(2) == "1" else "Adams"
        curve = f"CVODE {method}, one output per solve"
        return [("x", curve, case, b["max_error_x"]), ("V", curve, case, b["max_error_V"])]
    m = re.match(r"BM_cvode_amortised/case:\d+/rtol_exp:(\d+)/bdf:(\d)/outputs:(\d+)", name)
    if m:
        method = "BDF" if m.group(2) == "1" else "Adams"
        curve = f"CVODE {method}, {m.group(3)} outputs per solve"
        return [("x", curve, case, b["max_error_x"]), ("V", curve, case, b["max_error_V"])]
    m = re.match(r"BM_geometric_fixed/case:\d+/steps:(\d+)/outputs:(\d+)", name)
    if m:
        per = "one output per solve" if m.group(2) == "1" else f"{m.group(2)} outputs per solve"
        curve = f"RKMK4 fixed step, {per}"
        return [("x", curve, case, b["max_error_x"]), ("V", curve, case, b["max_error_V"])]
    m = re.match(r"BM_hybrid/case:\d+/tol_exp:(\d+)/outputs:(\d+)", name)
    if m:
        per = "one output per solve" if m.group(2) == "1" else f"{m.group(2)} outputs per solve"
        curve = f"hybrid, {per}"
        return [("x", curve, case, b["max_error_x"]), ("V", curve, case, b["max_error_V"])]
    return None


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    context, rows = load(sys.argv[1])
    out = sys.argv[2]
    curves = defaultdict(list)  # (panel, curve, case) -> [(err, ns, name)]
    for b in rows:
        for panel, curve, case, err in classify(b) or []:
            curves[(panel, curve, case)].append((err, per_eval_ns(b), b["name"]))
    datdir = out + "_data"
    os.makedirs(datdir, exist_ok=True)
    plots = {"x": [], "V": []}
    for i, ((panel, curve, case), pts) in enumerate(sorted(curves.items())):
        fn = os.path.join(datdir, f"curve{i}.dat")
        with open(fn, "w") as f:
            for err, ns, _ in sorted(pts):
                f.write(f"{max(err, 1e-17):.6g} {ns:.6g}\n")
        plots[panel].append((fn, f"{curve} [{case}]"))

    gp = [
        'set terminal pngcairo size 1500,650 enhanced font "DejaVu Sans,10"',
        f'set output "{out}.png"',
        "set logscale xy",
        "set format x '10^{%L}'",
        "set format y '10^{%L}'",
        "set grid",
        "set key outside bottom center maxrows 6 font ',8'",
        "set ylabel 'cost per evaluation (ns, median)'",
        "set multiplot layout 1,2",
    ]
    for panel, title in (("x", "attitude: max ||x - x_{ref}||_F"), ("V", "velocity: max |V - V_{ref}|")):
        gp.append(f"set title 'Work-precision, {title}'")
        gp.append(f"set xlabel 'max error against CVODE rtol 1e-13'")
        parts = [f"'{fn}' using 1:2 with linespoints pt {j % 13 + 1} title '{t}'"
                 for j, (fn, t) in enumerate(plots[panel])]
        gp.append("plot " + ", \\\n  ".join(parts))
    gp.append("unset multiplot")
    script = out + ".gp"
    with open(script, "w") as f:
        f.write("\n".join(gp) + "\n")
    subprocess.run(["gnuplot", script], check=True)

    # Summary table.
    lines = ["| case | closed form | its max error | its cost (ns) | cheapest CVODE at that error "
             "| CVODE cost (ns) | ratio |", "|---|---|---|---|---|---|---|"]
    for case in sorted({k[2] for k in curves}):
        for panel, closed in (("x", "x^ (Theorem 4)"), ("V", "V^2 (Theorem 3)")):
            key = (panel, closed, case)
            if key not in curves:
                continue
            err, ns, _ = curves[key][0]
            best = None
            for (p, curve, c), pts in curves.items():
                if p != panel or c != case or not curve.startswith("CVODE") or "one output" not in curve:
                    continue
                for e2, ns2, name in pts:
                    if e2 <= err and (best is None or ns2 < best[1]):
                        best = (name, ns2, e2)
            if best:
                lines.append(f"| {case} | {closed} | {err:.3g} | {ns:.1f} | `{best[0]}` (error "
                             f"{best[2]:.2g}) | {best[1]:.0f} | {best[1] / ns:.0f} |")
            else:
                lines.append(f"| {case} | {closed} | {err:.3g} | {ns:.1f} | none reached it | | |")
    ctx = [f"- host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs at "
           f"{context.get('mhz_per_cpu', '?')} MHz; library build type "
           f"{context.get('library_build_type', '?')}; run {context.get('date', '?')}"]
    with open(out + ".md", "w") as f:
        f.write("\n".join(ctx + [""] + lines) + "\n\n")
        f.write("| benchmark | median cost per evaluation (ns) | errors |\n|---|---|---|\n")
        for b in rows:
            errs = ", ".join(f"{k}={b[k]:.3g}" for k in ("max_error", "max_error_x", "max_error_V") if k in b)
            f.write(f"| `{b['name']}` {b.get('label', '')} | {per_eval_ns(b):.1f} | {errs} |\n")
    print(f"wrote {out}.png and {out}.md")


if __name__ == "__main__":
    main()
