#!/usr/bin/env bash
# The facts printed beside the thesis-experiment figures (docs/figures/NAME.txt, which
# docs/experiments-2d.md and docs/experiments-3d.md quote) are what the code prints now:
# each named experiment runs again and its output is compared with the committed file,
# apart from the paths it wrote and the times (wall seconds, the passes' seconds and shares).
# On a difference: bash scripts/make-doc-figures.sh, then update the prose that quotes it.
#   docs_figures.sh REVMESH SOURCE_DIR WORKDIR [NAME...]   (default: every docs/figures/*.txt)
set -uo pipefail
revmesh=$1
src=$2
work=$3
shift 3
if [ $# = 0 ]; then
  for f in "$src"/docs/figures/*.txt; do set -- "$@" "$(basename "$f" .txt)"; done
fi
rm -rf "$work"
mkdir -p "$work"
failed=0
# The lines that must match: no "wrote ..." line, and in every table the columns of
# times (headed "wall s", "seconds", "share") blanked. The tables are right-aligned, so a
# column's values end where its heading ends and begin after the heading before it.
normalise() {
  /usr/bin/python3 -c '
import sys
timed = ("wall s", "seconds", "share")
spans = []  # (begin, end) of the current table'"'"'s time columns
for line in sys.stdin.read().splitlines():
    if line.startswith("wrote "):
        continue
    heads = [h for h in timed if h in line]
    if heads:
        spans = []
        for h in heads:
            end = line.index(h) + len(h)
            begin = len(line[: line.index(h)].rstrip())
            spans.append((begin, end))
    elif line.strip() and not line.startswith(("-", "experiment:")):
        for begin, end in spans:
            line = line[:begin] + " " * max(0, min(end, len(line)) - begin) + line[end:]
    print(line.rstrip())
'
}
for name in "$@"; do
  committed="$src/docs/figures/$name.txt"
  if [ ! -f "$committed" ]; then
    echo "FAIL $name: no $committed"
    failed=1
    continue
  fi
  if ! "$revmesh" experiment "$name" --out "$work/$name" >"$work/$name.txt" 2>"$work/$name.err"; then
    echo "FAIL $name: exited non-zero: $(tail -n 2 "$work/$name.err")"
    failed=1
    continue
  fi
  if ! diff <(normalise <"$committed") <(normalise <"$work/$name.txt") >"$work/$name.diff"; then
    echo "FAIL $name: docs/figures/$name.txt is not what the code prints now (< committed, > now);"
    echo "     run scripts/make-doc-figures.sh and update the prose that quotes it"
    cat "$work/$name.diff"
    failed=1
  fi
done
[ "$failed" = 0 ] && echo "docs figures: $# experiments print what docs/figures says"
exit "$failed"
