#!/usr/bin/env bash
# `revmesh experiment NAME --plan` run through GNU parallel with -j2, then --collect: each
# run's final.vtu and stats.csv (the seconds column aside) must be byte-identical to the
# serial experiment's, and --collect must draw the same table (wall times aside).
#   plan_parallel.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
command -v parallel >/dev/null || { echo "FAIL GNU parallel not installed (scripts/setup.sh)"; exit 1; }
failed=0
fail() { echo "FAIL $*"; failed=1; }
strip_seconds() { sed 's/,[^,]*$//' "$1"; }
for name in 3d-twist-angles 3d-reverse 2d-threshold; do
  "$revmesh" experiment "$name" --out "serial-$name" >"serial-$name.txt" 2>/dev/null ||
    fail "$name: serial experiment exited $?"
  "$revmesh" experiment "$name" --plan --out "par-$name" >"$name.plan" || fail "$name: --plan exited $?"
  lines=$(grep -c . "$name.plan")
  parallel --will-cite -j2 --halt now,fail=1 <"$name.plan" || fail "$name: a planned run failed"
  "$revmesh" experiment "$name" --collect --out "par-$name" >"par-$name.txt" 2>/dev/null ||
    fail "$name: --collect exited $?"
  runs=0
  while IFS= read -r dir; do
    sub=${dir#serial-$name/}
    runs=$((runs + 1))
    cmp -s "$dir/final.vtu" "par-$name/$sub/final.vtu" || fail "$name/$sub: final.vtu differs"
    cmp -s <(strip_seconds "$dir/stats.csv") <(strip_seconds "par-$name/$sub/stats.csv") ||
      fail "$name/$sub: stats.csv differs beyond the seconds column"
  done < <(find "serial-$name" -name summary.json -printf '%h\n' | sort)
  [ "$runs" = "$lines" ] || fail "$name: $runs serial runs, $lines planned"
  # The tables agree but for the time columns.
  cmp -s <(sed -E 's/[0-9]+\.[0-9]{2}  / t  /g; s#(serial|par)-##g' "serial-$name.txt") \
    <(sed -E 's/[0-9]+\.[0-9]{2}  / t  /g; s#(serial|par)-##g' "par-$name.txt") ||
    fail "$name: --collect's table differs from the serial experiment's"
  echo "ok    $name: $lines runs through parallel -j2, outputs byte-identical"
done
"$revmesh" experiment 3d-twist-angles --collect --out missing >/dev/null 2>&1 &&
  fail "--collect on a directory without the runs succeeded"
[ "$failed" = 0 ] && echo "plan_parallel: all passed"
exit "$failed"
