#!/usr/bin/env bash
# The chapter-5 experiments that are quick enough for the default run, end to end through
# `revmesh experiment` and scripts/plot_experiment3d.py: their tables say what the thesis
# comparison in docs/experiments-3d.md relies on, and their figures are written. Also
# --dirichlet-form thesis and --version from the command line.
#   experiments.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
failed=0
fail() { echo "FAIL $*"; failed=1; }

# 5.2.5: shape back (0 on the boundary), topology not, undo restores the input.
"$revmesh" experiment 3d-reverse --out rev >rev.txt 2>rev.err || fail "3d-reverse exited $?: $(tail -n 2 rev.err)"
row=$(grep -E '^ +1152 ' rev.txt)
set -- $row
[ "${3:-}" = 0 ] || fail "3d-reverse: shape not back on the boundary: $row"
[ "${5:-}" = no ] || fail "3d-reverse: same topology should be 'no': $row"
[ "${7:-}" = yes ] || fail "3d-reverse: --undo did not restore the input: $row"
[ -s rev/reverse.png ] || fail "3d-reverse: no figure"
grep -q '"there_and_back": true' rev/there-and-back/summary.json || fail "3d-reverse: summary does not say there and back"

# 5.2.1: every pass of both runs has a time, and the shares add up to 100 %.
"$revmesh" experiment 3d-pass-timings --out passes >passes.txt 2>passes.err || fail "3d-pass-timings exited $?"
for run in twist stretch; do
  total=$(awk -v r=$run '$1 == r { gsub("%", "", $6); s += $6 } END { printf "%.0f", s }' passes.txt)
  [ "$total" = 100 ] || fail "3d-pass-timings: $run shares add up to $total %"
  /usr/bin/python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["passes"]; sys.exit(0 if all("seconds" in v for v in p.values()) and len(p) == 4 else 1)' \
    passes/$run/summary.json || fail "3d-pass-timings: $run summary.json lacks pass seconds"
done
[ -s passes/passes.png ] || fail "3d-pass-timings: no figure"

# 5.2.2.3: four angles, the table and the figure.
"$revmesh" experiment 3d-twist-angles --out angles >angles.txt 2>angles.err || fail "3d-twist-angles exited $?"
[ "$(grep -cE '^ +(90|180|270|360) ' angles.txt)" = 4 ] || fail "3d-twist-angles: not four rows: $(cat angles.txt)"
[ -s angles/angles.png ] || fail "3d-twist-angles: no figure"

# The thesis's energy as written: named in the summary, below 0 for the rest shape.
"$revmesh" run --dirichlet-form thesis --steps 10 --frames none --out thesis --quiet || fail "thesis form run exited $?"
/usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s["metric"] == "dirichlet-thesis" and s["initial"]["worst"] < 0 else 1)' \
  thesis/summary.json || fail "--dirichlet-form thesis: summary metric / initial energy wrong"
"$revmesh" run --dirichlet-form wrong --steps 2 --out bad 2>/dev/null && fail "--dirichlet-form wrong accepted"

# --version: "revmesh X.Y.Z (commit C)".
"$revmesh" --version | grep -qE '^revmesh [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]+(-dirty)?|unknown)\)$' ||
  fail "--version says: $("$revmesh" --version 2>&1)"

[ "$failed" = 0 ] && echo "experiments: all passed"
exit "$failed"
