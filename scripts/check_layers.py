#!/usr/bin/env python3
"""The layers of revmesh's library and which may use which (docs/architecture.md, "Layers").

Every #include "..." of a project header in predicates/, reference/, invariants/ and
include/revmesh/ must point to the file's own layer or to one it may use. Prints each
violation as FILE:LINE and exits 1 if there is one.

    scripts/check_layers.py [ROOT]     (ROOT: the source tree, default: this repository)
"""
import pathlib
import re
import sys

# Layer -> the layers it may use (besides itself), bottom to top. Replay may not use the
# remesher: the oracle judges a trace without the code that wrote it.
MAY_USE = {
    "predicates": set(),
    "mesh": {"predicates"},
    "io": {"mesh", "predicates"},
    "invariants": {"mesh", "predicates"},
    "generate": {"io", "invariants", "mesh", "predicates"},
    "remesh": {"invariants", "mesh", "predicates"},
    "replay": {"io", "invariants", "mesh", "predicates"},
    "run": {"remesh", "replay", "generate", "io", "invariants", "mesh", "predicates"},
    "cli": {"run", "remesh", "replay", "generate", "io", "invariants", "mesh", "predicates"},
}
# Public headers under include/revmesh/ belong to the layer they expose.
PUBLIC = {"include/revmesh/oracle.hpp": "replay", "include/revmesh/rapidcheck.hpp": "generate"}

INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^">]+)[">]')


def layer_of(rel):
    """The layer of a path relative to the root, or None outside the library."""
    if rel in PUBLIC:
        return PUBLIC[rel]
    if rel.startswith("revmesh/") and "include/" + rel in PUBLIC:
        return PUBLIC["include/" + rel]
    parts = rel.split("/")
    if parts[0] in ("predicates", "invariants"):
        return parts[0]
    if parts[0] == "reference" and len(parts) > 2 and parts[1] in MAY_USE:
        return parts[1]
    return None


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    bad = 0
    files = [p for d in ("predicates", "reference", "invariants", "include/revmesh")
             for p in sorted((root / d).rglob("*")) if p.suffix in (".hpp", ".cpp", ".h")]
    for path in files:
        rel = path.relative_to(root).as_posix()
        own = layer_of(rel)
        if own is None:
            if rel.startswith("reference/"):
                print(f"{rel}: in no layer (reference/ has only layer folders)")
                bad += 1
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            used = layer_of(m.group(1))
            if used is not None and used != own and used not in MAY_USE[own]:
                print(f"{rel}:{n}: layer {own} may not use layer {used} ({m.group(1)})")
                bad += 1
    if bad:
        print(f"{bad} layering violation(s)")
        return 1
    print(f"layers ok: {len(files)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
