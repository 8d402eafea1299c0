#!/usr/bin/env bash
# The API docs (docs/Doxyfile, docs/api.md): doxygen documents the installed headers
# without a single warning (an undocumented public name is one), and the configuration
# does catch an undocumented name: the same run on a copy of one header with a new
# undocumented function must fail and name it.
# Usage: api_docs.sh DOXYGEN SOURCE_DIR WORK_DIR
set -euo pipefail
doxygen=$1 src=$2 work=$3
if ! command -v "$doxygen" >/dev/null 2>&1; then
  echo "FAIL: doxygen not found ('$doxygen'): scripts/setup.sh installs it (Debian: doxygen)"
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
cd "$src"

# 1. The repository: no warning, exit 0.
if ! REVMESH_DOXYGEN_OUT="$work/repo" "$doxygen" docs/Doxyfile 2>"$work/repo.warnings" ||
  [ -s "$work/repo.warnings" ]; then
  sort -u "$work/repo.warnings" >"$work/repo.unique"
  echo "FAIL: doxygen docs/Doxyfile: $(grep -c . "$work/repo.unique") warnings (document these):"
  cat "$work/repo.unique"
  exit 1
fi
[ -f "$work/repo/html/index.html" ] || { echo "FAIL: no $work/repo/html/index.html"; exit 1; }

# 2. The check can fail: reference/run/exit_codes.hpp with one more, undocumented, function.
probe=api_docs_probe_undocumented
mkdir -p "$work/bad/reference/run"
sed "s|^}  // namespace revmesh|int $probe(int x);\n}  // namespace revmesh|" \
  reference/run/exit_codes.hpp >"$work/bad/reference/run/exit_codes.hpp"
grep -q "$probe" "$work/bad/reference/run/exit_codes.hpp"
if { cat docs/Doxyfile
     echo "EXCLUDE += reference/run/exit_codes.hpp"
     echo "INPUT += $work/bad"
     echo "OUTPUT_DIRECTORY = $work/bad-out"; } | "$doxygen" - 2>"$work/bad.warnings" >/dev/null; then
  echo "FAIL: doxygen accepted an undocumented public function"
  exit 1
fi
if ! grep -q "$probe" "$work/bad.warnings"; then
  echo "FAIL: doxygen failed, but not on the undocumented function:"
  cat "$work/bad.warnings"
  exit 1
fi
echo "api_docs test ok"
