#!/usr/bin/env bash
# libFuzzer: builds build-fuzz/ (clang, -DPRISM_FUZZ=ON: -fsanitize=fuzzer,address,undefined), runs
# the CPU-side unit tests on that instrumented build (fuzz_unit_tests: the bad-input corpus, every
# regression input, the scene/image/cube/environment tests; ASan, UBSan, LeakSanitizer), then runs
# each target of fuzz/targets.h for a while, seeded from tests/bad, tests/data, assets/scenes and
# tests/fuzz-corpus. Every crash, leak, timeout or out-of-memory input it finds is copied to
# tests/fuzz-corpus/<target>/ (the normal suite replays that folder: FuzzRegressions.*) and the
# script fails, naming the files. The growing working corpus stays in build-fuzz/corpus/.
#
# usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default: 30 s each; scene image mesh)
#
# Reproducible runs: libFuzzer's random seed is PRISM_FUZZ_SEED (default 1), never the clock, and
# PRISM_FUZZ_RUNS="scene:4000,image:4000,mesh:80000" bounds each target by a number of inputs
# instead of by time (SECONDS_PER_TARGET stays the ceiling). With both, and a fresh corpus (as in
# CI), every run tries the same inputs, so a failure found in CI is found again here.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene image mesh)
bash "$root/scripts/setup.sh"

build=${PRISM_FUZZ_BUILD_DIR:-$root/build-fuzz}
log=$build/build.log
mkdir -p "$build"
echo "prism: building the fuzz targets in $build (log: $log)" >&2
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPRISM_FUZZ=ON \
    >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
fi
cmake --build "$build" -j"$(nproc)" --target fuzz_unit_tests "${targets[@]/#/fuzz_}" >"$log" 2>&1 || { grep -E 'error' "$log" | head -n 20 >&2; tail -n 20 "$log" >&2; exit 1; }

# Seeds. Image and mesh inputs start with one byte that picks the file's extension (targets.h).
seeds=$build/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{scene,image,mesh}
prefixed() {  # prefixed BYTE FILE DIR: the file with the byte in front, unless it is large
  [ "$(stat -c %s "$2")" -le 65536 ] || return 0
  { printf "\\x$1"; cat "$2"; } >"$3/$(basename "$2")"
}
cp "$root"/tests/bad/scenes/*.json "$root"/assets/scenes/*.json "$seeds/scene/"
for f in "$root"/tests/bad/images/* "$root"/tests/data/*.exr; do
  case $f in *.exr) prefixed 00 "$f" "$seeds/image" ;; *.hdr) prefixed 01 "$f" "$seeds/image" ;;
             *.png) prefixed 02 "$f" "$seeds/image" ;; *.jpg) prefixed 03 "$f" "$seeds/image" ;; esac
done
gen=$build/seeds-generated
mkdir -p "$gen"
# A few encodings the corpus lacks, made by oiiotool: RLE RGBE, tiled and zip OpenEXR, JPEG, 16-bit and grey PNG.
oiiotool --pattern fill:top=0.1,0.2,0.3:bottom=2,1,0.5 32x16 3 -d float -o "$gen/rle.hdr" \
         --pattern checker:width=4:height=4 32x16 4 -d half --tile 16 16 -o "$gen/tiled.exr" \
         --pattern constant:color=0.5,0.25,1 32x16 3 -d half --compression zip -o "$gen/zip.exr" \
         --pattern checker 32x16 3 -d half --compression piz -o "$gen/piz.exr" \
         --pattern checker 32x16 3 -d half --compression dwaa -o "$gen/dwaa.exr" \
         --pattern checker 16x8 3 -d uint8 -o "$gen/small.jpg" \
         --pattern fill:left=0,0,0:right=1,1,1 16x8 3 -d uint16 -o "$gen/sixteen.png" \
         --pattern constant:color=0.5 8x8 1 -d uint8 -o "$gen/grey.png" >/dev/null 2>&1 || true
for f in "$gen"/*; do
  case $f in *.exr) prefixed 00 "$f" "$seeds/image" ;; *.hdr) prefixed 01 "$f" "$seeds/image" ;;
             *.png) prefixed 02 "$f" "$seeds/image" ;; *.jpg) prefixed 03 "$f" "$seeds/image" ;; esac
done
for f in "$root"/tests/bad/meshes/* "$root"/tests/data/*.gltf; do
  case $f in *.obj) prefixed 00 "$f" "$seeds/mesh" ;; *.gltf) prefixed 01 "$f" "$seeds/mesh" ;; *.glb) prefixed 02 "$f" "$seeds/mesh" ;; esac
done
printf '\x00v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 4\nf 1 3 4 2\n' >"$seeds/mesh/small.obj"

supp=$root/fuzz/lsan.supp
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:detect_stack_use_after_return=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$supp}

status=0
echo "fuzz: the unit tests on the instrumented build (log: $build/fuzz_unit_tests.log)" >&2
if ! ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=1 "$build/fuzz/fuzz_unit_tests" --gtest_brief=1 >"$build/fuzz_unit_tests.log" 2>&1; then
  status=1
  echo "fuzz: fuzz_unit_tests FAILED:" >&2
  grep -a -E -m 20 'Failure|FAILED|ERROR|runtime error|SUMMARY' "$build/fuzz_unit_tests.log" >&2 || true
fi
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t artifacts=$build/artifacts/$t
  mkdir -p "$corpus" "$artifacts" "$root/tests/fuzz-corpus/$t"
  rm -f "$artifacts"/*
  extra=()
  # OpenImageIO's PNG reader leaks a string on every failed read (fuzz/lsan.supp): each such input
  # would cost a full leak scan, two orders of magnitude slower. Leaks are checked when the found
  # inputs are replayed (FuzzRegressions under scripts/sanitize.sh) instead.
  [ "$t" != image ] || extra+=(-detect_leaks=0)
  runs=$(tr ',' '\n' <<<"${PRISM_FUZZ_RUNS:-}" | sed -n "s/^$t://p" | head -n 1)
  [ -z "$runs" ] || extra+=(-runs="$runs")
  echo "fuzz: $t for ${runs:+$runs inputs, at most }${seconds} s, seed ${PRISM_FUZZ_SEED:-1} (log: $build/fuzz_$t.log)" >&2
  set +e
  "$build/fuzz/fuzz_$t" -seed="${PRISM_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 \
    -dict="$root/fuzz/$t.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 "${extra[@]}" \
    "$corpus" "$seeds/$t" "$root/tests/fuzz-corpus/$t" >"$build/fuzz_$t.log" 2>&1
  rc=$?
  set -e
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$build/fuzz_$t.log" |
    sed "s/^/  $t /" >&2 || true
  found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) 2>/dev/null)
  if [ -n "$found" ] || [ $rc -ne 0 ]; then
    status=1
    echo "fuzz: $t FAILED (exit $rc); the report is in $build/fuzz_$t.log:" >&2
    grep -E -m 12 'ERROR|SUMMARY|runtime error|==[0-9]+==|#[0-9]+ 0x' "$build/fuzz_$t.log" | head -n 12 >&2 || true
    for f in $found; do
      cp "$f" "$root/tests/fuzz-corpus/$t/"
      echo "fuzz: kept $(basename "$f") in tests/fuzz-corpus/$t/ (replayed by FuzzRegressions.*)" >&2
    done
  fi
done
[ $status -eq 0 ] && echo "fuzz: ${targets[*]} ran clean" >&2
exit $status
