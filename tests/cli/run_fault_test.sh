#!/usr/bin/env bash
# Runtime faults through `prism capture` and `prism bake`, as a user meets them: a lost device or an
# out-of-memory error in the middle of a run, injected by tests/fault/vk_fault.cpp (LD_PRELOAD,
# PRISM_VK_FAULT; see that file). Each must end in one message that names the Vulkan call, the
# result and the frame, exit 1 (not a crash, not a hang), no validation error, and no output file.
# usage: run_fault_test.sh CASE PRISM_BINARY FAULT_LIBRARY WORK_DIR DATA_DIR
set -euo pipefail
case_name=$1 prism=$2 fault_lib=$3 work=$4/$1 data=$5
rm -rf "$work" && mkdir -p "$work"
small=(--width 160 --height 90)
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_fault SPEC "fragment"... -- prism args: runs prism with the fault, checks the one message.
expect_fault() {
  local spec=$1; shift
  local fragments=()
  while [ "$1" != "--" ]; do fragments+=("$1"); shift; done; shift
  rm -f "$work/faults.log"
  set +e
  PRISM_VK_FAULT=$spec PRISM_VK_FAULT_LOG=$work/faults.log LD_PRELOAD=$fault_lib \
    timeout 300 "$prism" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  set -e
  [ $rc -ne 124 ] || fail "$spec: hung (killed after 300 s)"
  [ $rc -eq 1 ] || { cat "$work/stderr" >&2; fail "$spec: exit $rc, expected 1"; }
  [ -s "$work/faults.log" ] || fail "$spec: the fault was never injected (the call count is off?)"
  [ "$(grep -c . "$work/stderr")" -eq 1 ] || { cat "$work/stderr" >&2; fail "$spec: not exactly one message"; }
  grep -q '^prism: error: ' "$work/stderr" || { cat "$work/stderr" >&2; fail "$spec: not a prism error"; }
  for f in "${fragments[@]}"; do
    grep -qF -- "$f" "$work/stderr" || { cat "$work/stderr" >&2; fail "$spec: the message lacks '$f'"; }
  done
  if grep -qi 'validation' "$work/stderr"; then cat "$work/stderr" >&2; fail "$spec: validation errors"; fi
}
no_output() { for f in "$@"; do [ ! -e "$f" ] || fail "$(basename "$f") was written after the fault"; done; }

case $case_name in
  capture_device_lost)
    # The 12th submit is in the middle of frame 2 or 3 (the fenced clock submits once per pass).
    # Submit 16: inside the frames. The renderer's construction submits first (the clock check,
    # uploads, the BRDF table, the texture arrays), so an index below that fails before frame 0.
    expect_fault 'submit:device_lost@16' "Vulkan device lost" "vkQueueSubmit2" "VK_ERROR_DEVICE_LOST" "frame " " of 6: " \
      -- capture --validate --frames 6 "${small[@]}" --out "$work/frame.png" --profile "$work/trace.json"
    no_output "$work/frame.png" "$work/trace.json"
    # The device is lost while waiting for a frame's work.
    expect_fault 'wait:device_lost@40' "Vulkan device lost" "vkWaitForFences" "frame " \
      -- capture --validate --frames 6 "${small[@]}" --out "$work/frame.exr"
    no_output "$work/frame.exr"
    ;;
  capture_out_of_memory)
    expect_fault 'submit:out_of_device_memory@16' "VK_ERROR_OUT_OF_DEVICE_MEMORY" "vkQueueSubmit2" "frame " \
      -- capture --validate --frames 6 "${small[@]}" --out "$work/frame.png"
    no_output "$work/frame.png"
    ;;
  bake_device_lost)
    expect_fault 'submit:device_lost@3' "Vulkan device lost" "VK_ERROR_DEVICE_LOST" \
      -- bake --validate --env "$data/orientation_latlong_128x64.exr" --size 16 --out "$work/probe.exr"
    no_output "$work/probe.exr"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
