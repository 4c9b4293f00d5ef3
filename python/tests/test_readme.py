"""The README's Python example runs as printed, and what it prints is true: rcubic's J (by the
example's own trapezoid rule) is its exact energy and below scipy's."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_readme_python_example():
    text = (ROOT / "README.md").read_text()
    match = re.search(r"```python\n(.*?)```", text, re.S)
    assert match, "README.md has no ```python block"
    out = subprocess.run([sys.executable, "-c", match.group(1)], capture_output=True, text=True,
                         check=True).stdout
    values = {name: (float(J), float(peak)) for name, J, peak in re.findall(
        r"(scipy|rcubic) *: J = ([0-9.]+) rad\^2/s\^3, peak \|alpha\| = ([0-9.]+)", out)}
    assert set(values) == {"scipy", "rcubic"}, out
    exact = float(re.search(r"rcubic's own J: ([0-9.]+)", out).group(1))
    assert abs(values["rcubic"][0] - exact) <= 1e-3 * exact
    assert values["rcubic"][0] < values["scipy"][0]
