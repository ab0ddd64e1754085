#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds build-sanitize/ (-DPRISM_SANITIZE=ON) and
# runs the unit tests (LeakSanitizer on) and a short validated capture and bake (leak detection off:
# Mesa's LLVM JIT leaks on exit, outside prism). Any sanitizer report fails. Not yet part of CI.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
build=$root/build-sanitize
log=$build/build.log
mkdir -p "$build"
echo "prism: building the sanitizer configuration in $build (log: $log)" >&2
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPRISM_SANITIZE=ON >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
fi
cmake --build "$build" -j"$(nproc)" --target prism prism_unit_tests >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ASAN_OPTIONS=detect_leaks=1 "$build/tests/prism_unit_tests" --gtest_brief=1
ASAN_OPTIONS=detect_leaks=0 "$build/apps/prism" capture --validate --frames 3 --width 160 --height 90 \
  --scene "$root/assets/scenes/meshes.json" --out "$out/frame.png" >/dev/null
ASAN_OPTIONS=detect_leaks=0 "$build/apps/prism" bake --validate --env "$root/tests/data/orientation_latlong_128x64.exr" \
  --size 16 --out "$out/probe.exr" >/dev/null
echo "sanitize: unit tests, capture and bake ran clean"
