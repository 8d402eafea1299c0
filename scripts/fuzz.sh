#!/usr/bin/env bash
# libFuzzer campaigns for the mesh readers (fuzz/fuzz_read_mesh.cpp, docs/fuzz-campaign.md).
#   scripts/fuzz.sh [SECONDS] [FORMAT...]     FORMAT: vtu msh medit tetgen trace (default: all)
# (trace: the trace reader and replay, fuzz/fuzz_trace.cpp)
# Configures a clang build in build-fuzz (REVMESH_LIBFUZZER=ON), builds the harnesses, then
# runs them one at a time for SECONDS each (default 600) on a working copy of the seed corpus
# (build-fuzz/corpus-work/FORMAT, kept between runs). Crashes, leaks and timeouts go to
# build-fuzz/artifacts/FORMAT/; logs to build-fuzz/logs/FORMAT.log.
# Environment: FUZZ_NICE (default 10), FUZZ_BUILD_JOBS (default 1), FUZZ_ARGS (extra
# libFuzzer flags), FUZZ_NO_BUILD=1 (run the harnesses already built). Exit status 1 if any harness found something.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
secs="${1:-600}"
shift || true
formats=("$@")
[ ${#formats[@]} -eq 0 ] && formats=(vtu msh medit tetgen trace)
build="$root/build-fuzz"
nice_level="${FUZZ_NICE:-10}"

if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  if [ ! -f "$build/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DREVMESH_LIBFUZZER=ON -DBUILD_TESTING=ON \
      -DREVMESH_BENCH=OFF >/dev/null
  fi
  nice -n "$nice_level" cmake --build "$build" -j "${FUZZ_BUILD_JOBS:-1}" \
    --target fuzz_harnesses >/dev/null
fi

# Dictionaries: the keywords each reader compares against.
mkdir -p "$build/dict"
printf '%s\n' '"<VTKFile"' '"</VTKFile>"' '"UnstructuredGrid"' '"<Piece"' '"</Piece>"' \
  '"NumberOfPoints=\"4\""' '"NumberOfCells=\"2\""' '"<Points>"' '"</Points>"' '"<Cells>"' \
  '"</Cells>"' '"<PointData>"' '"<CellData>"' '"<FieldData>"' '"<DataArray"' '"</DataArray>"' \
  '"/>"' '"type=\"Float64\""' '"type=\"Float32\""' '"type=\"Int64\""' '"type=\"UInt8\""' \
  '"type=\"Int32\""' '"type=\"UInt64\""' '"Name=\"connectivity\""' '"Name=\"offsets\""' \
  '"Name=\"types\""' '"Name=\"material\""' '"NumberOfComponents=\"3\""' \
  '"format=\"ascii\""' '"format=\"binary\""' '"format=\"appended\""' '"offset=\"0\""' \
  '"<AppendedData"' '"</AppendedData>"' '"encoding=\"raw\""' '"encoding=\"base64\""' \
  '"byte_order=\"BigEndian\""' '"header_type=\"UInt64\""' \
  '"compressor=\"vtkZLibDataCompressor\""' '"<!--"' '"-->"' '"<![CDATA["' '"]]>"' '"<?"' \
  '"?>"' '"="' '"_"' >"$build/dict/vtu.dict"
printf '%s\n' '"$MeshFormat"' '"$EndMeshFormat"' '"$Nodes"' '"$EndNodes"' '"$Elements"' \
  '"$EndElements"' '"$NodeData"' '"$EndNodeData"' '"$Entities"' '"$EndEntities"' \
  '"\"material\""' '"2.2 0 8"' '"4.1 0 8"' '" 15 "' '" 4 "' '" 2 "' '" 1 "' '" 0 "' \
  >"$build/dict/msh.dict"
printf '%s\n' '"MeshVersionFormatted"' '"Dimension"' '"Vertices"' '"Triangles"' \
  '"Tetrahedra"' '"End"' '"Edges"' '"Quadrilaterals"' '"Hexahedra"' '"Corners"' \
  '"RequiredVertices"' '"Normals"' '"NormalAtVertices"' '"TetrahedraP2"' '"#"' \
  >"$build/dict/medit.dict"
printf '%s\n' '"\x0a#ELE\x0a"' '"#"' '" 3 "' '" 2 "' '" 4 "' '" 10 "' '" 0 "' '" 1 "' \
  >"$build/dict/tetgen.dict"
printf '%s\n' '"{\"op\":"' '"\"flip\""' '"\"flip23\""' '"\"flip32\""' '"\"contraction\""' \
  '"\"insertion\""' '"\"smoothing\""' '"\"deform\""' '"\"edge_removal\""' '"\"remove\":"' \
  '"\"add\":"' '"\"new_vertices\":"' '"\"moved\":"' '"\"id\":"' '"\"world\":"' \
  '"\"material\":"' '"[[0,1,2]]"' '"[0.5,0.5]"' '"\x0a"' >"$build/dict/trace.dict"

status=0
summary=()
for f in "${formats[@]}"; do
  work="$build/corpus-work/$f"
  art="$build/artifacts/$f"
  log="$build/logs/$f.log"
  mkdir -p "$work" "$art" "$build/logs"
  cp -n "$root/fuzz/corpus/$f/"* "$work/" 2>/dev/null || true
  before=$(find "$art" -type f | wc -l)
  harness=fuzz_read_$f
  [ "$f" = trace ] && harness=fuzz_trace
  echo "== $harness: ${secs}s, corpus $(ls "$work" | wc -l) files, log $log"
  set +e
  (cd "$build" && nice -n "$nice_level" "$build/fuzz/$harness" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -max_total_time="$secs" -print_final_stats=1 \
    -dict="$build/dict/$f.dict" -artifact_prefix="$art/" ${FUZZ_ARGS:-} "$work") >"$log" 2>&1
  rc=$?
  set -e
  after=$(find "$art" -type f | wc -l)
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  found=$((after - before))
  echo "$last"
  stats=$(echo "$last" | grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*/[0-9]*[a-zA-Z]*' || true)
  line="$harness: rc $rc, execs ${execs:-?}, exec/s ${rate:-?}, ${stats:-no stats}, corpus \
files $(ls "$work" | wc -l), new artifacts $found"
  echo "$line"
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    status=1
    grep -E 'ERROR|BUG|SUMMARY|Test unit written' "$log" | head -n 8 || true
  fi
  summary+=("$line")
done
echo "== summary (${secs}s per harness)"
printf '%s\n' "${summary[@]}"
exit $status
