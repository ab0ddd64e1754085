#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds build-sanitize/ (-DPRISM_SANITIZE=ON) and
# runs the unit tests and the robustness tests (the bad-input corpus through the loaders, every
# fuzzer regression input replayed; LeakSanitizer on, fuzz/lsan.supp for a leak inside
# OpenImageIO), a short validated capture and bake, and the bad-input corpus through the sanitized
# `prism capture` (leak detection off for the binary: Mesa's LLVM JIT leaks on exit, outside prism).
# Any sanitizer report fails. .ci/run runs it after the test suite (about 5.5 min from scratch on 2 cores).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
build=${PRISM_SANITIZE_BUILD_DIR:-$root/build-sanitize}
log=$build/build.log
mkdir -p "$build"
echo "prism: building the sanitizer configuration in $build (log: $log)" >&2
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 -g1: line numbers in the reports, and half the build time of -O2 -g (3.7 against 8.3 min on 2 cores).
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DPRISM_SANITIZE=ON >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
fi
cmake --build "$build" -j"$(nproc)" --target prism prism_unit_tests prism_robust_tests prism_vk_fault >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$root/fuzz/lsan.supp
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ASAN_OPTIONS=detect_leaks=1 "$build/tests/prism_unit_tests" --gtest_brief=1
ASAN_OPTIONS=detect_leaks=1 "$build/tests/prism_robust_tests" --gtest_brief=1
ASAN_OPTIONS=detect_leaks=0 "$build/apps/prism" capture --validate --frames 3 --width 160 --height 90 \
  --scene "$root/assets/scenes/meshes.json" --out "$out/frame.png" >/dev/null
ASAN_OPTIONS=detect_leaks=0 "$build/apps/prism" bake --validate --env "$root/tests/data/orientation_latlong_128x64.exr" \
  --size 16 --out "$out/probe.exr" >/dev/null
# Every error path of `prism capture` (many of them after the device and renderer exist): an ASan
# or UBSan report is more than the one line of message the script allows, and fails the case.
# (libpng's own error lines get through here: image_io's stderr capture is off under ASan.)
ASAN_OPTIONS=detect_leaks=0 PRISM_BAD_INPUT_TIMEOUT=120 PRISM_BAD_INPUT_IGNORE='^libpng (error|warning): ' bash "$root/tests/cli/run_bad_inputs.sh" "$build/apps/prism" \
  "$out/bad" "$root/tests/bad"
# Runtime faults (a lost device, out of memory in the middle of a run: tests/cli/run_fault_test.sh)
# through the sanitized binary: the unwinding after a failed submit or wait, with ASan watching.
# The fault library is preloaded ahead of libasan, hence verify_asan_link_order=0.
for c in capture_device_lost capture_out_of_memory bake_device_lost; do
  ASAN_OPTIONS=detect_leaks=0:verify_asan_link_order=0 bash "$root/tests/cli/run_fault_test.sh" "$c" "$build/apps/prism" \
    "$build/tests/libprism_vk_fault.so" "$out/fault" "$root/tests/data"
done
echo "sanitize: unit and robustness tests, capture, bake, the bad inputs and the runtime faults ran clean"
