#!/usr/bin/python3
"""Writes docs/benchmarks.md from Google Benchmark JSON: the current figures, one table per
group of benchmarks, each with the command that reproduces it.

Two ways to get the JSON:

  # build the benchmarks and run them here (medians of --repetitions runs)
  cmake --preset bench && cmake --build build/bench -j2 --target rcubic-bench rcubic-bench-batch
  /usr/bin/python3 bench/benchmarks_md.py --run [--repetitions 3] [--build build/bench]

  # or take JSON already written with --benchmark_out=FILE --benchmark_out_format=json
  # (with --benchmark_repetitions=N --benchmark_report_aggregates_only=true for medians)
  /usr/bin/python3 bench/benchmarks_md.py --json rcubic-bench.json rcubic-bench-batch.json

Options that add measurements made by the other scripts of bench/ (their output is included
verbatim, with their command): --compile-time (bench/compile_time.sh), --studies
(rcubic-spline-passes and rcubic-knot-times, built with --target), --python PYTHONPATH
(bench/python_spline_bench.py and bench/python_fit_bench.py with that PYTHONPATH, e.g.
build/default/python). The hybrid table is bench/hybrid_vs_integrator.py on the same JSON.

--out (default docs/benchmarks.md) is written; a benchmark that the JSON lacks leaves its
section out, and the file says which sections are missing. Standard library only.

--sections REGEX regenerates only the sections whose titles match (with --run, only their
benchmarks are run) and puts them into the existing --out in place of the old ones (a new
section goes before "Ratios in one run"); each such section says when and how it was made, and
carries its own ratios, so that it does not pass for part of the file's full run:

  /usr/bin/python3 bench/benchmarks_md.py --run --sections '^(Spline build|Threads)$'
"""
import argparse
import datetime
import json
import os
import pathlib
import platform
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
AGG = "--benchmark_repetitions={r} --benchmark_report_aggregates_only=true"

# (title, binary, filter regex, what the rows measure). The filter selects the section's rows
# and is the --benchmark_filter of its reproducing command.
SECTIONS = [
    ("Closed forms: one evaluation", "rcubic-bench",
     r"^BM_(V1|V2|V2_jet|xhat|xhat_with_angular_velocity|construction)/",
     "Theorems 2-4 at one t, coefficients built (`BM_construction`: building them). Arg 0 is "
     "Example 9, 1 Example 10. Counters: the max error over the 64 times against CVODE at "
     "rtol 1e-13."),
    ("Closed forms: the floor of x-hat's operation mix", "rcubic-bench", r"^BM_floor_",
     "A kernel with x-hat's mix of operations, with glibc's sincos and with `fast_sincos`, "
     "timed in the same run as the closed forms."),
    ("Closed forms: batch evaluation", "rcubic-bench-batch", r"^BM_",
     "`x_batch` and `V2_batch` against a loop of single evaluations, `-O3 -march=native "
     "-fno-math-errno` (a separate binary). Time per point."),
    ("CVODE: one output per solve", "rcubic-bench", r"^BM_cvode_single_time/",
     "A fresh solve from t0 to one output time (the closed forms' 64 times), Adams (bdf:0) or "
     "BDF (bdf:1) at rtol 10^-rtol_exp; counters: the max errors."),
    ("CVODE: amortised over many outputs", "rcubic-bench", r"^BM_cvode_amortised/",
     "One solve to 100 or 1000 sorted outputs on [t0, t0 + 10]; time per output."),
    ("Geometric integrator (RKMK4, fixed steps)", "rcubic-bench", r"^BM_geometric_fixed/",
     "`solve_geometric_fixed` with `steps` steps per unit time to 1 or 1000 outputs on "
     "[t0, t0 + 10]; time per output; counters: the max errors against CVODE at rtol 1e-13."),
    ("Hybrid evaluator", "rcubic-bench", r"^BM_hybrid",
     "`solve_hybrid` at tolerance 10^-tol_exp, time per output; `BM_hybrid_cost_ratios` "
     "measures the cost ratios of the cost rule."),
    ("Spline build", "rcubic-bench", r"^BM_(spline_build|rotvec_baseline_build)/",
     "n keyframes on a random walk with 0.1, 0.5 or 1 rad steps (second arg 0, 1, 2), natural "
     "ends, unit time steps (n = 10⁴, 3·10⁴ and 10⁵: 0.1 and 0.5 rad only); "
     "`BM_rotvec_baseline_build` is the C² rotation-vector spline (the construction of scipy's "
     "RotationSpline) on the same keyframes. Counters: Newton iterations, residual, J, the "
     "baseline's J and peak |V'| over the spline's, and of one more build the heap it held at "
     "its peak and the heap the spline keeps, per keyframe (bytes requested through operator "
     "new, reserved capacity included: `bench/bench_memory.hpp`), and the minor page faults per "
     "keyframe (getrusage)."),
    ("Spline build against the rotation-vector spline, paired", "rcubic-bench",
     r"^BM_spline_build_vs_baseline/",
     "Blocks of 8 builds of each, alternating, so that the machine's drift cancels: `ratio` "
     "is the median of the paired ratios."),
    ("Threads", "rcubic-bench", r"^BM_spline_build_threads/",
     "The build with `SplineOptions::threads` = 1 or 2 (last arg), wall-clock time; counters "
     "as in \"Spline build\"."),
    ("Periodic ends", "rcubic-bench", r"^BM_spline_build_loop/",
     "n keyframes around a closed curve, natural (0) or periodic (1) ends."),
    ("Spline evaluation", "rcubic-bench", r"^BM_spline_evaluate/",
     "One `evaluate(t)` (x, V, V', V'') at pseudo-random t, same keyframes as the build."),
    ("Exact residual", "rcubic-bench", r"^BM_spline_exact_residual/",
     "Hard irregular sets: the build, and `residual()` (`reported`) against a long double "
     "re-integration of the knot data (`true_residual`)."),
    ("Convergence on irregular keyframes", "rcubic-bench",
     r"^BM_spline_(irregular_family|irregular_loop|smooth_irregular)/",
     "Families of hard keyframe sets (tests/support/irregular_keyframes.hpp): how many seeds "
     "converge, the slowest converged build and the slowest failure (wall ms). Row 5 of the "
     "family is beyond the tested classes."),
    ("Planning", "rcubic-bench", r"^BM_planning_(solve|extrema|retimed_uniform|retimed|"
     r"optimise_times|sample_per_point)_100",
     "101 keyframes on a walk with steps in [0.1, 1] rad; limits at 60 % of the spline's "
     "peaks. Counters: what each call achieved."),
    ("Knot times", "rcubic-bench", r"^BM_planning_(optimise_times|retimed)_family/",
     "`optimise_times` and `retimed` with their defaults on the knot-time families: seeds 1-5 "
     "of a mild 30-keyframe walk, 6 a 12-keyframe slew, 7 the slew at rest at both ends."),
    ("Batch sampling", "rcubic-bench", r"^BM_sampling_",
     "10^4 or 10^6 times into a preallocated buffer: the batch `evaluate` on sorted or "
     "shuffled times against one `evaluate(t)` per point; time per point."),
    ("Pose splines", "rcubic-bench", r"^BM_pose_",
     "Build and one evaluation of a pose spline on the keyframes of `BM_spline_build` with "
     "the same arguments; read against those rows (ratios below)."),
]

# Ratios measured in one run: (title, numerator pattern, denominator pattern). Each pattern
# has one group, the key that pairs the rows.
RATIOS = [
    ("spline build / rotation-vector spline build", r"^BM_spline_build/(\d+/\d+)$",
     r"^BM_rotvec_baseline_build/(\d+/\d+)$"),
    ("build on 2 threads / on 1 thread (the real ratio is the speed-up; CPU time counts the "
     "calling thread only; a speed-up needs a free core, which a loaded machine does not have)",
     r"^BM_spline_build_threads/(\d+/\d+)/2/real_time$",
     r"^BM_spline_build_threads/(\d+/\d+)/1/real_time$"),
    ("periodic / natural ends", r"^BM_spline_build_loop/(\d+)/1$",
     r"^BM_spline_build_loop/(\d+)/0$"),
    ("pose build / attitude build", r"^BM_pose_build/(\d+/\d+)$", r"^BM_spline_build/(\d+/\d+)$"),
    ("pose evaluate / attitude evaluate", r"^BM_pose_evaluate/(\d+/\d+)$",
     r"^BM_spline_evaluate/(\d+/\d+)$"),
    ("x_batch / x loop (per point)", r"^BM_x_batch/(\d+)$", r"^BM_x_loop/(\d+)$"),
    ("V2_batch / V2 loop (per point)", r"^BM_V2_batch/(\d+)$", r"^BM_V2_loop/(\d+)$"),
    ("batch evaluate, sorted / one evaluate per point", r"^BM_sampling_batch_sorted_100/(\d+)$",
     r"^BM_sampling_evaluate_per_point_100/(\d+)$"),
    ("fast_sincos floor / glibc floor", r"^BM_floor_fast()$", r"^BM_floor_glibc()$"),
]


def fmt(v):
    if isinstance(v, str):
        return v
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e6:
        return f"{v:.4g}"
    return f"{v:.3g}"


def load(paths):
    """{binary: {"context": ..., "rows": {name: {"real", "cpu", "unit", counters...}}}}"""
    out = {}
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "aggregate_name",
            "aggregate_unit", "family_index", "per_family_instance_index", "label",
            "error_occurred", "error_message"}
    for path in paths:
        data = json.loads(pathlib.Path(path).read_text())
        exe = pathlib.Path(data["context"].get("executable", path)).name
        rows = {}
        for b in data["benchmarks"]:
            if b.get("error_occurred"):
                continue
            agg = b.get("aggregate_name")
            if b.get("run_type") == "aggregate" and agg != "median":
                continue
            name = b.get("run_name", b["name"])
            if agg is None and name in rows and rows[name].get("_median"):
                continue
            row = {"real": b["real_time"], "cpu": b["cpu_time"], "unit": b["time_unit"],
                   "label": b.get("label", ""), "_median": agg == "median"}
            for k, v in b.items():
                if k not in skip and isinstance(v, (int, float)):
                    row[k] = v
            rows[name] = row
        out[exe] = {"context": data["context"], "rows": rows, "path": str(path)}
    return out


def command(binary, filt, reps):
    return (f"build/bench/bench/{binary} --benchmark_filter='{filt}' " + AGG.format(r=reps))


def table(rows, names):
    counters = []
    for n in names:
        for k in rows[n]:
            if k not in ("real", "cpu", "unit", "label", "_median") and k not in counters:
                counters.append(k)
    head = ["benchmark", "real", "CPU"] + counters
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for n in names:
        r = rows[n]
        label = f" ({r['label']})" if r["label"] else ""
        cells = [f"`{n}`{label}", f"{fmt(r['real'])} {r['unit']}", f"{fmt(r['cpu'])} {r['unit']}"]
        cells += [fmt(r[c]) if c in r else "" for c in counters]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def seconds(row):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[row["unit"]]
    return row["real"] * scale, row["cpu"] * scale


def ratio_lines(all_rows, only=None):
    """The ratio tables of RATIOS among all_rows; with `only`, of the numerators in it."""
    lines = []
    for title, num, den in RATIOS:
        pairs = []
        for n, r in all_rows.items():
            m = re.match(num, n)
            if not m or (only is not None and n not in only):
                continue
            for d, q in all_rows.items():
                k = re.match(den, d)
                if k and k.group(1) == m.group(1):
                    (nr, nc), (dr, dc) = seconds(r), seconds(q)
                    pairs.append((n, d, nr / dr, nc / dc))
        if not pairs:
            continue
        lines += [f"**{title}**", "", "| numerator | denominator | real ratio | CPU ratio |",
                  "|---|---|---|---|"]
        lines += [f"| `{n}` | `{d}` | {fr:.3g} | {fc:.3g} |" for n, d, fr, fc in pairs]
        lines.append("")
    return lines


def run(cmd, env=None, cwd=ROOT):
    print("+", cmd if isinstance(cmd, str) else " ".join(cmd), file=sys.stderr)
    p = subprocess.run(cmd, shell=isinstance(cmd, str), capture_output=True, text=True,
                       env=env, cwd=cwd)
    if p.returncode not in (0, 1):
        raise SystemExit(f"{cmd} failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    return p.stdout


def git(*args):
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, cwd=ROOT,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def split_sections(lines):
    """(preamble, [(title, lines)]) of a Markdown file's "## " sections."""
    pre, sections = [], []
    for line in lines:
        if line.startswith("## "):
            sections.append((line[3:].strip(), [line]))
        elif sections:
            sections[-1][1].append(line)
        else:
            pre.append(line)
    return pre, sections


def splice_sections(out, md, wanted, today, load_avg, how):
    """Puts the sections of md whose titles are wanted into the file `out` in place of its own
    (a new one before "Ratios in one run"), each saying when and how it was made."""
    _, new = split_sections(md)
    new = [(t, ls) for t, ls in new if wanted(t)]
    if not new:
        raise SystemExit("--sections: no section of this run matches")
    pre, old = split_sections(out.read_text().split("\n"))
    note = (f"*This section alone was regenerated on {today} at commit "
            f"`{git('rev-parse', '--short', 'HEAD')}` (load average {load_avg}) by `{how}`; "
            f"the file's other sections are from the run its header names, so compare rows "
            f"within this section only.*")
    titles = [t for t, _ in old]
    for title, lines in new:
        lines = [lines[0], "", note] + lines[1:]
        if title in titles:
            old[titles.index(title)] = (title, lines)
        else:
            at = titles.index("Ratios in one run") if "Ratios in one run" in titles else len(old)
            old.insert(at, (title, lines))
            titles.insert(at, title)
    text = "\n".join(pre + [line for _, ls in old for line in ls]).rstrip() + "\n"
    out.write_text(text)
    print(f"updated {', '.join(t for t, _ in new)} in {out}", file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", action="store_true", help="run the bench binaries of --build")
    ap.add_argument("--build", default="build/bench")
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--json", nargs="*", default=[])
    ap.add_argument("--compile-time", action="store_true")
    ap.add_argument("--compile-rounds", type=int, default=3)
    ap.add_argument("--planner-compile", metavar="LIBRARY",
                    help="also run bench/compile_time.sh planner with RCUBIC_PRECOMPILED_LIB=LIBRARY "
                         "(librcubic_precompiled.a of a Release build)")
    ap.add_argument("--python", metavar="PYTHONPATH")
    ap.add_argument("--fit-trajectories", type=int, default=2000,
                    help="--trajectories of bench/python_fit_bench.py (its default is 10000)")
    ap.add_argument("--studies", action="store_true",
                    help="also run rcubic-spline-passes and rcubic-knot-times of --build")
    ap.add_argument("--passes-memory-keys", type=int, nargs="*", default=[10_000, 100_000],
                    help="with --studies: rcubic-spline-passes N memory for each N")
    ap.add_argument("--out", default=str(ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--sections", metavar="REGEX",
                    help="regenerate only the sections whose titles match, in place in --out")
    args = ap.parse_args()
    wanted = (lambda title: re.search(args.sections, title) is not None) if args.sections \
        else (lambda title: True)

    paths = list(args.json)
    if args.run:
        build = (ROOT / args.build).resolve()
        (build / "json").mkdir(exist_ok=True)
        for exe in ("rcubic-bench", "rcubic-bench-batch"):
            filters = [f for t, b, f, _ in SECTIONS if b == exe and wanted(t)]
            if not filters:
                continue
            out = build / "json" / f"{exe}.json"
            run([str(build / "bench" / exe), *AGG.format(r=args.repetitions).split(),
                 *([f"--benchmark_filter={'|'.join(f'({f})' for f in filters)}"]
                   if args.sections else []),
                 f"--benchmark_out={out}", "--benchmark_out_format=json"])
            paths.append(out)
    if not paths and not (args.run and args.sections):
        ap.error("give --run or --json FILE...")
    data = load(paths)
    reps = args.repetitions
    ctx = next(iter(data.values()), {"context": {}})["context"]
    all_rows = {}
    for d in data.values():
        all_rows.update(d["rows"])

    regenerate = [f"--repetitions {reps}"]
    if args.compile_time:
        regenerate.append("--compile-time")
    if args.planner_compile:
        regenerate.append(f"--planner-compile {args.planner_compile}")
    if args.studies:
        regenerate.append("--studies")
    if args.python:
        regenerate.append(f"--python {args.python}")
    if args.sections:
        regenerate.append(f"--sections '{args.sections}'")
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    load_avg = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    md = [
        "# Benchmarks",
        "",
        "<!-- Generated by bench/benchmarks_md.py; do not edit by hand. -->",
        "",
        f"The current figures, written by `bench/benchmarks_md.py` on {today} (Google "
        f"Benchmark runs of {', '.join(sorted({d['context'].get('date', '?') for d in data.values()}))}) at commit "
        f"`{git('rev-parse', '--short', 'HEAD')}` (branch `{git('rev-parse', '--abbrev-ref', 'HEAD')}`; "
        f"the measured code, the headers and bench/bench_*, last changed in "
        f"`{git('log', '-1', '--format=%h', '--', ':(glob)include/**/*.hpp', 'bench/bench_main.cpp', 'bench/bench_approx.cpp', 'bench/bench_batch.cpp', 'bench/bench_cvode.cpp', 'bench/bench_floor.cpp', 'bench/bench_geometric.cpp', 'bench/bench_planning.cpp', 'bench/bench_pose.cpp', 'bench/bench_spline.cpp', 'bench/bench_cases.hpp', 'bench/bench_evaluate.hpp', 'bench/bench_random_walk.hpp')}`).",
        f"Machine: a shared {ctx.get('num_cpus', '?')}-core machine "
        f"({platform.machine()}, {ctx.get('mhz_per_cpu', '?')} MHz; load average {load_avg} "
        f"when the file was written; other builds ran at the same time), g++ -O2 (preset "
        f"`bench`; `rcubic-bench-batch` at -O3 -march=native -fno-math-errno). Each figure is "
        f"the median of {reps} repetitions. Absolute times drift by tens of percent on such a "
        f"machine: read the ratios, which are taken between rows of one run. Under load the "
        f"real (wall) time includes time spent waiting for a core, so the CPU time is the "
        f"better figure of a single-threaded benchmark (`BM_spline_build_threads` and "
        f"`BM_spline_build_vs_baseline` are timed in wall time on purpose).",
        "",
        "Regenerate everything (history of earlier figures: `git log -p docs/benchmarks.md`):",
        "",
        "```sh",
        "cmake --preset bench && cmake --build build/bench -j2 --target rcubic-bench rcubic-bench-batch"
        + (" rcubic-spline-passes rcubic-knot-times" if args.studies else ""),
        *(["cmake --preset default && cmake --build build/default -j2 --target rcubic_python"]
          if args.python else []),
        "/usr/bin/python3 bench/benchmarks_md.py --run " + " ".join(regenerate),
        "```",
        "",
        "Each table gives its own command; `--benchmark_filter='^<row>$'` reproduces one row. "
        "Times are per iteration (per point or per output where the section says so), real "
        "(wall) and CPU; the other columns are the benchmark's counters.",
        "",
    ]
    missing = []
    for title, binary, filt, what in SECTIONS:
        names = [n for n in data.get(binary, {"rows": {}})["rows"] if re.search(filt, n)]
        if not names:
            missing.append(title)
            continue
        md += [f"## {title}", "", what, "", "```sh", command(binary, filt, reps), "```", ""]
        md += table(data[binary]["rows"], names) + [""]
        if args.sections:  # the ratios of these rows, from this run
            md += ratio_lines(all_rows, only=set(names))

    rl = ratio_lines(all_rows)
    if rl:
        md += ["## Ratios in one run", "",
               "From the rows above (same run): numerator time over denominator time.", ""]
        md += rl

    bench_json = next((d["path"] for e, d in data.items() if e == "rcubic-bench"), None)
    if bench_json and any(n.startswith("BM_hybrid/") for n in all_rows):
        out = run(["/usr/bin/python3", str(ROOT / "bench" / "hybrid_vs_integrator.py"),
                   bench_json])
        md += ["## The hybrid against the integrator alone at the same accuracy", "",
               "`bench/hybrid_vs_integrator.py` on the JSON of the run above: each `BM_hybrid` "
               "row against the `BM_geometric_fixed` row with the fewest steps whose max error "
               "is at most the hybrid's; a ratio above 1 is a row where the hybrid is slower.",
               "", "```sh", command("rcubic-bench", "BM_hybrid/|BM_geometric_fixed/", reps)
               + " --benchmark_out=hybrid.json --benchmark_out_format=json",
               "/usr/bin/python3 bench/hybrid_vs_integrator.py hybrid.json", "```", "", "```",
               out.rstrip(), "```", ""]

    if args.compile_time:
        out = run(["bash", str(ROOT / "bench" / "compile_time.sh"), str(args.compile_rounds)])
        md += ["## Compile time of the headers", "",
               "Front-end cost (`g++ -std=c++20 -fsyntax-only`) of one-line translation units, "
               "against `<Eigen/Dense>`; medians of the rounds.", "", "```sh",
               f"bench/compile_time.sh {args.compile_rounds}", "```", "", "```",
               out.rstrip(), "```", ""]
    else:
        missing.append("Compile time of the headers (`bench/compile_time.sh`)")

    if args.planner_compile:
        out = run(["bash", str(ROOT / "bench" / "compile_time.sh"), "planner",
                   str(args.compile_rounds)],
                  env={**os.environ, "RCUBIC_PRECOMPILED_LIB": args.planner_compile})
        md += ["## Compile time of a planner unit, header-only and precompiled", "",
               "`bench/planner_unit.cpp` (a spline, its exact extrema, retiming, knot-time "
               "optimisation and sampling) at -O2, header-only and with `-DRCUBIC_PRECOMPILED=1` "
               "(what linking `rcubic::precompiled` adds); medians of the rounds, wall and CPU "
               "seconds and peak memory. Both objects are linked and must print the same plan.",
               "", "```sh", f"RCUBIC_PRECOMPILED_LIB={args.planner_compile} "
               f"bench/compile_time.sh planner {args.compile_rounds}", "```", "", "```",
               out.rstrip(), "```", ""]
    else:
        missing.append("Compile time of a planner unit (`bench/compile_time.sh planner`)")

    if args.studies:
        build = (ROOT / args.build).resolve()
        for exe, title, what in (
                ("rcubic-spline-passes", "Where a build's time goes",
                 "The cost of one integration pass over all segments at each accuracy, and the "
                 "chord iteration's contraction (`bench/spline_passes.cpp`)."),
                ("rcubic-knot-times", "Knot times: the defaults on the families",
                 "`optimise_times` and `retimed` with their defaults on the mild walks and the "
                 "slew (`bench/knot_times_study.cpp`)."),
        ):
            if not wanted(title):
                continue
            out = run([str(build / "bench" / exe)])
            md += [f"## {title}", "", what, "", "```sh",
                   f"cmake --build build/bench --target {exe} && build/bench/bench/{exe}", "```",
                   "", "```", out.rstrip(), "```", ""]
        if args.passes_memory_keys and wanted("What a build holds in memory"):
            exe = "rcubic-spline-passes"
            md += ["## What a build holds in memory", "",
                   "The heap each structure of a build holds per keyframe (bytes requested "
                   "through operator new, reserved capacity included: `bench/bench_memory.hpp`), "
                   "which part of the solve holds it, and the minor page faults of one build "
                   "(`bench/spline_passes.cpp`), on the 0.5 rad walks of `BM_spline_build/<n>/1`.",
                   ""]
            for n in args.passes_memory_keys:
                out = run([str(build / "bench" / exe), str(n), "memory"])
                md += ["```sh", f"cmake --build build/bench --target {exe} && "
                       f"build/bench/bench/{exe} {n} memory", "```", "", "```", out.rstrip(),
                       "```", ""]
    else:
        missing += ["Where a build's time goes (`rcubic-spline-passes`)",
                    "Knot times: the defaults on the families (`rcubic-knot-times`)"]

    if args.python:
        env = dict(os.environ, PYTHONPATH=args.python)
        for script, title, extra in (
                ("python_spline_bench.py", "Python", []),
                ("python_fit_bench.py", "Scale-out",
                 ["--trajectories", str(args.fit_trajectories)])):
            if not wanted(title):
                continue
            out = run(["/usr/bin/python3", str(ROOT / "bench" / script), *extra], env=env)
            md += [f"## {title}", "", "```sh",
                   f"PYTHONPATH={args.python} /usr/bin/python3 bench/{script} "
                   + " ".join(extra), "```", "", out.rstrip(), ""]
    else:
        missing += ["Python (`bench/python_spline_bench.py`)",
                    "Scale-out (`bench/python_fit_bench.py`)"]

    if args.sections:
        splice_sections(pathlib.Path(args.out), md, wanted, today, load_avg,
                        "/usr/bin/python3 bench/benchmarks_md.py " + ("--run " if args.run else
                                                                     "--json ... ")
                        + " ".join(regenerate))
        return
    if missing:
        md += ["## Not in this run", "",
               "These sections need a measurement this run did not make; the commands above "
               "(or the script named) produce them:", ""]
        md += [f"- {m}" for m in missing] + [""]

    pathlib.Path(args.out).write_text("\n".join(md).rstrip() + "\n")
    print(f"wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
