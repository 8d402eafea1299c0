#!/usr/bin/env python3
"""Runs the manual's examples and compares what they print (docs/manual/*.md).

Every ```console block of a chapter is an example: lines starting with "$ " are commands,
run by bash in one fresh directory per chapter (so a chapter's blocks can build on each
other), with the built revmesh first on PATH; the lines after a command are what it must
print (stdout and stderr together). A line "..." stands for any number of lines; a
command that exits non-zero must say so with a last line "[exit N]".

    check_manual.py REVMESH [CHAPTER.md ...]     (default: every chapter)

Exits 1 with a diff-like report on the first chapter whose examples print anything else.
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

MANUAL = pathlib.Path(__file__).resolve().parent.parent / "docs" / "manual"
BLOCK = re.compile(r"^```console\n(.*?)^```", re.S | re.M)


def examples(text):
    """(command, expected lines) pairs of a chapter, in order."""
    out = []
    for block in BLOCK.findall(text):
        for line in block.splitlines():
            if line.startswith("$ "):
                out.append((line[2:], []))
            elif out:
                out[-1][1].append(line)
    return out


def matches(expected, actual):
    """Line-by-line match, "..." matching any run of lines (also none)."""
    if not expected:
        return not actual
    if expected[0] == "...":
        return any(matches(expected[1:], actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and expected[0] == actual[0] and matches(expected[1:], actual[1:])


def run_chapter(revmesh, path):
    cases = examples(path.read_text(encoding="utf-8"))
    if not cases:
        return [f"{path.name}: no ```console example"]
    problems = []
    env = dict(os.environ, PATH=f"{pathlib.Path(revmesh).resolve().parent}:{os.environ['PATH']}")
    env.pop("REVMESH_SCRIPTS", None)
    with tempfile.TemporaryDirectory() as work:
        for command, expected in cases:
            r = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True, text=True,
                               timeout=600)
            actual = (r.stdout + r.stderr).splitlines()
            if r.returncode != 0:
                actual.append(f"[exit {r.returncode}]")
            if not matches(expected, actual):
                problems.append(f"{path.name}: $ {command}\n  expected:\n    " + "\n    ".join(expected)
                                + "\n  printed:\n    " + "\n    ".join(actual))
    return problems


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    chapters = [pathlib.Path(p) for p in sys.argv[2:]] or sorted(MANUAL.glob("[0-9]*.md"))
    problems = [p for c in chapters for p in run_chapter(sys.argv[1], c)]
    if problems:
        print("\n".join(problems))
        print(f"check_manual: {len(problems)} example(s) print something else")
        return 1
    print(f"check_manual: the examples of {len(chapters)} chapters print what the manual says")
    return 0


if __name__ == "__main__":
    sys.exit(main())
