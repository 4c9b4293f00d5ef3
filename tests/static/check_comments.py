#!/usr/bin/env python3
"""Checks the house rules for the text of the headers under include/ (run by check_layering.py,
i.e. by the ctest test header_layering):

  - no `[[deprecated]]` attribute anywhere (no compatibility aliases before 1.0);
  - no comment quotes a measurement: a percentage ("19 %"), a time ("0.26 us", "2.4 µs",
    "3 ms", "12 ns", "1.5 s" or "5 seconds"), or a speed ratio ("1.3 times faster", "15x
    slower", "faster by 2"). Measurements belong in docs/benchmarks.md with the command that
    reproduces them.

The patterns need a digit right before the unit or the ratio, so tolerances (1e-10), angles
(1/16 radian), counts ("2 threads", "6 halvings") and operators in code ("i % 3") are not
matched: only comment text is read, and "%" counts only after a number and not before another
operand. A comment is the text after `//` (outside a string literal) or inside `/* ... */`.

ALLOWED lists the hits that are known and owned by a pending change (file: pattern); the
check reports them on stderr without failing, and reports an entry that no longer matches.

Usage: check_comments.py <repository root>. Prints one line per violation; exit status 1 if
there is any, 0 otherwise. Standard library only.
"""
import pathlib
import re
import sys

# Known hits owned by a pending change, each (path under include/rcubic/, the matched text);
# empty when nothing is pending.
ALLOWED: list = []

# A number standing alone: not an exponent, index or the tail of a quotient ("H^2 s", "1/16").
NUMBER = r"(?<![\w.^_/*])\d+(?:\.\d+)?(?:[eE][-+]?\d+)?"
MEASUREMENT = re.compile(
    # a percentage: a number, then %, not followed by a digit (as in the code "n % 3")
    rf"{NUMBER}\s*%(?!\s*\d)"
    # a time: a number, then a unit of time other than the bare "s" (see SECONDS)
    rf"|{NUMBER}\s*(?:ns|us|µs|μs|ms|sec|secs|seconds?|milliseconds?|microseconds?|"
    r"nanoseconds?)\b(?![-'])"
    # a time without a number
    r"|\b(?:tens|hundreds|thousands)\s+of\s+(?:nano|micro|milli)?seconds\b"
    # a speed ratio: "1.3 times faster", "15x slower", "10× cheaper"
    rf"|{NUMBER}\s*(?:x|×|times)\s+(?:faster|slower|cheaper|quicker|more\s+expensive)\b"
    # "faster by 2", "slower by 30"
    rf"|\b(?:faster|slower|cheaper)\s+by\s+(?:a\s+factor\s+(?:of\s+)?)?{NUMBER}"
    # the machine a figure was taken on: "a 2-core machine"
    rf"|{NUMBER}-core\b",
    re.IGNORECASE,
)
# "1.5 s" is a time only in a comment line that speaks of speed: elsewhere "s" is a variable
# ("2 s steps", "H^2 s^(k-1)").
SECONDS = re.compile(rf"{NUMBER}\s*s\b(?![-'^(])", re.IGNORECASE)
SPEED = re.compile(r"\b(?:faster|slower|took|takes|run\s*time|wall)\b", re.IGNORECASE)
DEPRECATED = re.compile(r"\[\[\s*deprecated\b")
STRING = re.compile(r'"(?:\\.|[^"\\])*"')


def comments(text: str):
    """(line number, comment text) of every // comment and every line of a /* */ comment."""
    in_block = False
    for number, line in enumerate(text.splitlines(), 1):
        code = STRING.sub('""', line)
        found = []
        while code:
            if in_block:
                end = code.find("*/")
                found.append((code if end < 0 else code[:end]).lstrip(" *!<"))
                if end < 0:
                    break
                code, in_block = code[end + 2:], False
                continue
            line_at, block_at = code.find("//"), code.find("/*")
            if line_at >= 0 and (block_at < 0 or line_at < block_at):
                found.append(code[line_at + 2:].lstrip("/!<"))  # ///, //!, ///<
                break
            if block_at < 0:
                break
            code, in_block = code[block_at + 2:], True
        for part in found:
            if part.strip():
                yield number, part


def paragraphs(lines):
    """Comments on consecutive lines joined into one text (first line number, text), so that a
    phrase broken across lines ("1.3 times\n faster") is seen whole."""
    start, last, parts = None, None, []
    for number, text in lines:
        if parts and number != last + 1:
            yield start, "\n".join(parts)
            parts = []
        if not parts:
            start = number
        parts.append(text)
        last = number
    if parts:
        yield start, "\n".join(parts)


def findings(text: str):
    """(line number, kind, text) of every [[deprecated]] and every quoted measurement."""
    for number, line in enumerate(text.splitlines(), 1):
        if DEPRECATED.search(STRING.sub('""', line)):
            yield number, "deprecated", "[[deprecated]]"
    for number, comment in paragraphs(comments(text)):
        hits = list(MEASUREMENT.finditer(comment))
        if SPEED.search(comment):
            hits += SECONDS.finditer(comment)
        for match in hits:
            yield (number + comment.count("\n", 0, match.start()), "measurement",
                   " ".join(match.group(0).split()))


# The rule on the cases it must tell apart; checked on every run, so that an edit of a pattern
# that flags legitimate math, or misses a figure, fails the test.
SELF_TEST = """\
/// tol 1e-10, 1/16 radian, 2 threads, H^2 s^(k-1), 6 halvings, 3 rad, 1e-3 s^2
// at 1e-6 the step is 2 s long
int f(int i) { return i % 3; }  // "50 %" in a string
const char* m = "takes 5 ms";
/// takes 0.26 µs per output, 15x slower, 19 % more, faster by 2
/// about 1.3 times
/** faster; 2.5 s faster on a 2-core machine, tens of microseconds */
template <class S> using X [[deprecated("x")]] = S;
"""
SELF_TEST_EXPECTED = [(8, "deprecated", "[[deprecated]]"), (5, "measurement", "0.26 µs"),
                      (5, "measurement", "15x slower"), (5, "measurement", "19 %"),
                      (5, "measurement", "faster by 2"), (6, "measurement", "1.3 times faster"),
                      (7, "measurement", "2-core"), (7, "measurement", "tens of microseconds"),
                      (7, "measurement", "2.5 s")]


def check(root: pathlib.Path):
    """(problems, allowed hits, stale allow-list entries) for the headers under root."""
    got = list(findings(SELF_TEST))
    if got != SELF_TEST_EXPECTED:
        raise SystemExit(f"check_comments.py: self-test failed, found {got}")
    include_root = root / "include" / "rcubic"
    problems, allowed, used = [], [], set()
    for path in sorted(include_root.rglob("*.hpp")):
        name = path.relative_to(include_root).as_posix()
        for number, kind, hit in findings(path.read_text(encoding="utf-8")):
            if kind == "deprecated":
                problems.append(f"{name}:{number}: [[deprecated]] (no aliases before 1.0)")
                continue
            message = (f"{name}:{number}: comment quotes a measurement '{hit}' (figures "
                       "belong in docs/benchmarks.md)")
            if (name, hit) in ALLOWED:
                used.add((name, hit))
                allowed.append(message)
            else:
                problems.append(message)
    stale = [f"check_comments.py: ALLOWED entry {a} matches nothing" for a in ALLOWED
             if a not in used]
    return problems, allowed, stale


def main() -> int:
    problems, allowed, stale = check(pathlib.Path(sys.argv[1]).resolve())
    for line in allowed:
        print(f"allowed (pending): {line}", file=sys.stderr)
    for line in problems + stale:
        print(line)
    return 1 if problems or stale else 0


if __name__ == "__main__":
    sys.exit(main())
