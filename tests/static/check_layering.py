#!/usr/bin/env python3
"""Checks that the includes of every header under include/ obey the layers table of
docs/architecture.md (section "Layers"), which is the one statement of the allowed dependencies:

  - every header under include/rcubic/ has a row (a layer number) in that table;
  - a header includes rcubic headers of its own layer or of lower-numbered layers only;
  - Eigen is included only by the headers the table marks "(Eigen)" (written right after the
    header's name), SUNDIALS only by those it marks "(SUNDIALS)", so the README's statements
    about both stay true.

It also runs check_comments.py (no [[deprecated]], no timings or percentages in comments).

Usage: check_layering.py <repository root>. Prints one line per violation; exit status 1 if
there is any, 0 otherwise. Standard library only.
"""
import pathlib
import re
import sys

import check_comments


def read_layers(architecture: pathlib.Path):
    """{header: (layer, needs)} from the rows `| n | `rcubic/a.hpp`, ... | ... |`."""
    text = architecture.read_text(encoding="utf-8")
    section = text.split("\n## Layers", 1)[1].split("\n## ", 1)[0]
    layers = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].isdigit():
            continue
        for header, marker in re.findall(r"`rcubic/([^`]+\.hpp)`(?:\s*\((Eigen|SUNDIALS)\))?",
                                         cells[1]):
            if header in layers:
                raise SystemExit(f"architecture.md: {header} has two rows")
            layers[header] = (int(cells[0]), {marker} if marker else set())
    return layers


INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def main() -> int:
    root = pathlib.Path(sys.argv[1]).resolve()
    include_root = root / "include" / "rcubic"
    layers = read_layers(root / "docs" / "architecture.md")
    problems = []
    headers = sorted(p for p in include_root.rglob("*.hpp"))
    for path in headers:
        name = path.relative_to(include_root).as_posix()
        if name not in layers:
            problems.append(f"{name}: no row in the layers table of docs/architecture.md")
            continue
        layer, needs = layers[name]
        for kind, target in INCLUDE.findall(path.read_text(encoding="utf-8")):
            if kind == "<":
                if target.startswith("Eigen/") and "Eigen" not in needs:
                    problems.append(f"{name}: includes <{target}> but is not marked (Eigen)")
                if (target.startswith("sundials/") or target.startswith("cvode/") or
                        target.startswith("nvector/") or target.startswith("sunmatrix/") or
                        target.startswith("sunlinsol/") or target.startswith("sunnonlinsol/")) \
                        and "SUNDIALS" not in needs:
                    problems.append(f"{name}: includes <{target}> but is not marked (SUNDIALS)")
                if target.startswith("rcubic/"):
                    problems.append(f"{name}: includes <{target}>; use a relative \"...\" include")
                continue
            included = (path.parent / target).resolve()
            try:
                dep = included.relative_to(include_root).as_posix()
            except ValueError:
                problems.append(f"{name}: includes \"{target}\" outside include/rcubic/")
                continue
            if dep not in layers:
                problems.append(f"{name}: includes {dep}, which has no layer")
            elif layers[dep][0] > layer:
                problems.append(f"{name} (layer {layer}) includes {dep} (layer {layers[dep][0]})")
    for header in sorted(layers):
        if not (include_root / header).is_file():
            problems.append(f"docs/architecture.md lists rcubic/{header}, which does not exist")
    for p in problems:
        print(p)
    print(f"{len(headers)} headers checked, {len(problems)} layering problems")
    # The text rules of the same headers (no [[deprecated]], no measurements in comments).
    text_problems, allowed, stale = check_comments.check(root)
    for line in allowed:
        print(f"allowed until merged (check_comments.ALLOWED): {line}")
    for line in text_problems + stale:
        print(line)
    print(f"{len(text_problems) + len(stale)} comment and attribute problems")
    return 1 if problems or text_problems or stale else 0


if __name__ == "__main__":
    sys.exit(main())
