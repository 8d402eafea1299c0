import os
import sys

# The examples in docs/examples/python are imported by the tests.
SOURCE = os.environ.get("REVMESH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "docs", "examples", "python"))
