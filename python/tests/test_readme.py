"""The Python examples of the README and the user guide run as printed, and what they print is
true: rcubic's J (by the README example's own trapezoid rule) is its exact energy and below
scipy's; in the user guide's planning example the retimed spline is within the limits and no
longer than the uniform one, and optimise_times lowers J."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run_example(index, page="README.md"):
    """What the index-th ```python block of `page` prints, and the block printed after it."""
    text = (ROOT / page).read_text()
    blocks = re.findall(r"```python\n(.*?)```\n\nprints\n\n```\n(.*?)```", text, re.S)
    assert len(blocks) > index, f"{page} lacks a ```python block followed by its output"
    code, printed = blocks[index]
    assert not re.search(r"^\s*$", printed.splitlines()[0] if printed else "")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out == printed, (out, printed)
    return out


def test_readme_python_example():
    out = run_example(0)
    values = {name: (float(J), float(peak)) for name, J, peak in re.findall(
        r"(scipy|rcubic) *: J = ([0-9.]+) rad\^2/s\^3, peak \|alpha\| = ([0-9.]+)", out)}
    assert set(values) == {"scipy", "rcubic"}, out
    exact = float(re.search(r"rcubic's own J: ([0-9.]+)", out).group(1))
    assert abs(values["rcubic"][0] - exact) <= 1e-3 * exact
    assert values["rcubic"][0] < values["scipy"][0]


def test_user_guide_planning_example():
    out = run_example(0, "docs/user_guide.md")
    number = r"([0-9.]+)"
    uniform, segments, rate, accel = map(float, re.search(
        rf"retimed: {number} s uniform, {number} s per segment, max \|omega\| = {number}, "
        rf"max \|alpha\| = {number}", out).groups())
    assert segments <= uniform
    assert rate <= 1.0 and accel <= 2.0  # the example's limits, at the printed precision
    before, after = map(float, re.search(rf"J = {number} -> {number}", out).groups())
    assert after < before


def test_coming_from_scipy_script_before_and_after_the_swap():
    # docs/coming_from_scipy.md: the scipy script and the same with rcubic's RotationSpline
    # imported instead (only the import differs) print what the page shows.
    page = "docs/coming_from_scipy.md"
    text = (ROOT / page).read_text()
    before, after = re.findall(r"```python\n(.*?)```", text, re.S)[:2]
    swap = ("from scipy.spatial.transform import Rotation, RotationSpline\n",
            "from scipy.spatial.transform import Rotation\nfrom rcubic import RotationSpline\n")
    assert swap[0] in before and before.replace(*swap) == after
    scipy_out, rcubic_out = run_example(0, page), run_example(1, page)
    assert scipy_out != rcubic_out
    # Both print the keyframe times and count as scipy does.
    assert scipy_out.splitlines()[-1] == rcubic_out.splitlines()[-1] == "[0. 2. 3. 5.] 4"
