#!/usr/bin/env bash
# A long `revmesh run` stopped by SIGINT, then one stopped by SIGTERM: each must finish the
# step it is in, write all its outputs and exit 130; summary.json says "interrupted" with
# the steps completed, stats.csv has exactly the rows of those steps, the trace replays,
# and no temporary file is left. A run is also checked to say "running" while it runs.
#   run_signals.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$revmesh" generate rect -o rect.vtu >/dev/null || { echo "FAIL generate"; exit 1; }
failed=0
fail() { echo "FAIL $*"; failed=1; }

for sig in INT TERM; do
  out=out-$sig
  # The built-in rectangle stretched in very many small steps: far longer than the wait.
  "$revmesh" run --mesh rect.vtu --steps 1000000 --frames 1000 --trace "$out.jsonl" \
    --out "$out" --quiet 2>"$out.err" &
  pid=$!
  for _ in $(seq 100); do
    [ -s "$out/stats.csv" ] && [ "$(wc -l <"$out/stats.csv")" -gt 20 ] && break
    sleep 0.1
  done
  status=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' "$out/summary.json" 2>&1)
  [ "$status" = running ] || fail "$sig: summary.json while running says '$status'"
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  [ "$rc" = 130 ] || fail "$sig: exit code $rc, expected 130 ($(tail -n 2 "$out.err"))"
  /usr/bin/python3 - "$out" <<'PY' || failed=1
import json, sys, csv
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
problems = []
if s["status"] != "interrupted" or s["exit_code"] != 130:
    problems.append(f"summary status {s['status']} exit_code {s['exit_code']}")
rows = list(csv.DictReader(open(f"{out}/stats.csv")))
k = s["steps_completed"]
if k < 1 or len(rows) != 2 * k or int(rows[-1]["step"]) != k:
    problems.append(f"{len(rows)} stats rows for {k} completed steps")
if problems:
    print("FAIL " + "; ".join(problems))
    sys.exit(1)
print(f"ok    interrupted after step {k}: summary, {len(rows)} stats rows")
PY
  "$revmesh" replay --mesh rect.vtu --trace "$out.jsonl" >"$out.replay" 2>&1 ||
    fail "$sig: the trace of the interrupted run does not replay: $(tail -n 2 "$out.replay")"
  leftovers=$(find "$out" "$work" -maxdepth 3 -name '*.tmp*' | head -5)
  [ -z "$leftovers" ] || fail "$sig: temporary files left: $leftovers"
  grep -q "interrupted by signal" "$out.err" || fail "$sig: no line saying the run was interrupted"
done
[ "$failed" = 0 ] && echo "run_signals: all passed"
exit "$failed"
