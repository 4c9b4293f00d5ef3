#!/usr/bin/python3
"""Writes docs/python_acceleration.png: |V'(t)|, the angular acceleration, of scipy's
RotationSpline and of rcubic.RotationSpline on the keyframes of the README's Python example.

The example is read from README.md (its first ```python block) and run as it stands, so the
figure shows exactly the splines whose J and peak |alpha| the README prints. Needs gnuplot.

    PYTHONPATH=build/default/python /usr/bin/python3 docs/plot_python_acceleration.py
"""

import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def readme_example():
    text = (ROOT / "README.md").read_text()
    match = re.search(r"```python\n(.*?)```", text, re.S)
    if not match:
        sys.exit("plot_python_acceleration: no ```python block in README.md")
    return match.group(1)


def main():
    scope = {}
    exec(compile(readme_example(), "README.md (python example)", "exec"), scope)
    t, ours, theirs, times = scope["t"], scope["ours"], scope["theirs"], scope["times"]
    a_scipy = np.linalg.norm(theirs(t, 2), axis=1)
    a_rcubic = np.linalg.norm(ours(t, 2), axis=1)
    out = ROOT / "docs" / "python_acceleration.png"
    with tempfile.NamedTemporaryFile("w", suffix=".dat") as data:
        np.savetxt(data, np.column_stack([t, a_scipy, a_rcubic]))
        data.flush()
        script = f"""
set terminal pngcairo size 900,450 font ',10'
set output '{out}'
set xlabel 't (s)'
set ylabel "|V'(t)| (rad/s^2)"
set title "Angular acceleration on the README's 7 keyframes (knots at the grid lines)"
set xtics {times[1] - times[0]}
set grid xtics
set key below horizontal
plot '{data.name}' using 1:2 with lines lw 2 lc rgb '#d62728' title 'scipy RotationSpline', \\
     '' using 1:3 with lines lw 2 lc rgb '#1f77b4' title 'rcubic.RotationSpline (natural ends)'
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
