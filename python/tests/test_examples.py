"""The examples in docs/examples/python run and say what their docs say."""

import os
import subprocess
import sys

SOURCE = os.environ.get("REVMESH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(SOURCE, "docs", "examples", "python")


def run(script, *args):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args],
                          capture_output=True, text=True, timeout=300)


def test_the_remesher_is_valid_step_by_step():
    p = run("remesher.py")
    assert p.returncode == 0, p.stderr
    assert "step 4:" in p.stdout and "all valid" in p.stdout and "valid: True" in p.stdout


def test_the_remesher_with_a_bug_is_stopped_at_its_line():
    p = run("remesher.py", "--bug", "clockwise")
    assert p.returncode == 1, p.stderr
    assert "(flip): I1 inverted_material" in p.stdout


def test_the_property_test_finds_the_planted_bug_and_shrinks_it():
    p = run("toy_flip_property.py")
    assert p.returncode == 1, p.stderr
    assert "the property fails" in p.stdout and "degenerate" in p.stdout
    last = [l for l in p.stdout.splitlines() if l.strip().startswith("points =")][-1]
    assert last.count("[") - 1 <= 8  # shrunk to a few points
    fixed = run("toy_flip_property.py", "--fixed")
    assert fixed.returncode == 0 and "the property holds" in fixed.stdout
