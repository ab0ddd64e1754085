#!/usr/bin/env bash
# End-to-end tests of prism-view in a virtual X display (Xvfb), as a user runs it; the
# interactive cases drive the window with xdotool (resize, keys).
# usage: run_view_test.sh CASE PRISM_VIEW PRISM WORK_DIR
# Exits 77 (CTest: skipped) when xvfb-run, or xdotool for the interactive cases, is missing
# (unless PRISM_REQUIRE_GUI=1).
set -euo pipefail
case_name=$1 view=$2 prism=$3 out=$4 work=$4/${1#inner-}
fail() { echo "FAIL: $*" >&2; exit 1; }
# With PRISM_REQUIRE_GUI=1 (CI, which installs them through scripts/setup.sh) a missing tool fails.
need() {
  command -v "$1" >/dev/null && return 0
  [ "${PRISM_REQUIRE_GUI:-0}" = 1 ] && { echo "FAIL: $1 is not installed and PRISM_REQUIRE_GUI=1" >&2; exit 1; }
  echo "SKIP: $1 is not installed (scripts/setup.sh)"; exit 77
}
in_xvfb() { need xvfb-run; xvfb-run -a -s "-screen 0 1280x720x24" bash "${BASH_SOURCE[0]}" "inner-$case_name" "$view" "$prism" "$out"; }
small=(--width 320 --height 180 --dt 0.0166)

# Interactive helpers (inside Xvfb).
start_view() {  # start_view [ENV=VALUE...] -- args...: the viewer in the background, $pid
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done; shift
  env "${envs[@]}" "$view" "$@" >"$work/stdout" 2>"$work/stderr" &
  pid=$!
  wid=$(timeout 60 xdotool search --sync --onlyvisible --name '^prism-view' | head -n 1) || fail "no prism-view window appeared"
  wait_for "$work/stdout" "Esc, Q" 120  # the help comes once the swapchain and the renderer are made
}
wait_for() {  # wait_for FILE TEXT SECONDS
  for _ in $(seq 1 $(($3 * 5))); do
    grep -qF -- "$2" "$1" && return 0
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  cat "$work/stdout" "$work/stderr" >&2
  fail "'$2' did not appear in $(basename "$1")"
}
finish_view() {  # waits (up to 2 minutes) for the viewer; fails unless it exited 0
  for _ in $(seq 1 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  if kill -0 "$pid" 2>/dev/null; then kill "$pid"; fail "prism-view did not exit"; fi
  set +e; wait "$pid"; local rc=$?; set -e
  [ $rc -eq 0 ] || { cat "$work/stderr" >&2; fail "prism-view exited $rc"; }
}
key() { xdotool key --window "$wid" "$@"; }

# Faults injected in front of the Vulkan loader (tests/fault/vk_fault.cpp): PRISM_VK_FAULT_LIB names it.
need_fault_lib() { [ -f "${PRISM_VK_FAULT_LIB:-}" ] || fail "PRISM_VK_FAULT_LIB does not name the fault library"; }

case $case_name in
  screenshot|gltf|resize|keys|reload_error|orbit|swapchain_faults|swapchain_stuck|device_lost)
    rm -rf "$work" && mkdir -p "$work"
    in_xvfb
    ;;

  minimize)
    # Minimizing needs a window manager (an iconic window is the WM's business): jwm in the Xvfb.
    need xdotool; need jwm
    rm -rf "$work" && mkdir -p "$work"
    in_xvfb
    ;;

  inner-minimize)
    jwm >/dev/null 2>&1 &
    wm=$!
    trap 'kill $wm 2>/dev/null || true' EXIT
    sleep 1
    start_view -- --validate "${small[@]}"
    sleep 1
    xdotool windowminimize "$wid"
    wait_for "$work/stdout" "minimized: paused at frame" 60
    sleep 2  # paused: no frames meanwhile (the restore line says at which frame it resumes)
    paused=$(sed -n 's/.*paused at frame \([0-9]*\).*/\1/p' "$work/stdout" | head -n 1)
    xdotool windowmap "$wid"; xdotool windowactivate "$wid" 2>/dev/null || true
    wait_for "$work/stdout" "restored after" 60
    resumed=$(sed -n 's/.*nothing rendered meanwhile (frame \([0-9]*\)).*/\1/p' "$work/stdout" | head -n 1)
    [ "$paused" = "$resumed" ] || fail "frames rendered while minimized: paused at $paused, resumed at $resumed"
    sleep 1
    key q
    finish_view
    ;;

  inner-swapchain_faults)
    # Out of date at acquire (twice in a row) and at present, suboptimal at both: each time the
    # swapchain is recreated and the run goes on to a valid last frame, with no validation error.
    need xdotool; need_fault_lib
    start_view LD_PRELOAD="$PRISM_VK_FAULT_LIB" PRISM_VK_FAULT='acquire:out_of_date@4,acquire:out_of_date@5,present:out_of_date@8,acquire:suboptimal@11,present:suboptimal@14' \
      PRISM_VK_FAULT_LOG="$work/faults.log" -- --validate --frames 20 "${small[@]}" --screenshot "$work/shot.png"
    finish_view
    [ "$(grep -c . "$work/faults.log")" -eq 5 ] || { cat "$work/faults.log" >&2; fail "not every fault was injected"; }
    [ "$(grep -c 'swapchain out of date at frame' "$work/stdout")" -ge 2 ] || { cat "$work/stdout" >&2; fail "out of date not handled"; }
    grep -q 'swapchain suboptimal at frame' "$work/stdout" || { cat "$work/stdout" >&2; fail "suboptimal not handled"; }
    oiiotool --info "$work/shot.png" | grep -q '320 x  180' || fail "no valid last frame"
    "$prism" capture --frames 20 "${small[@]}" --out "$work/capture.png" >/dev/null
    idiff -fail 0.004 "$work/shot.png" "$work/capture.png" >"$work/idiff" || { cat "$work/idiff" >&2; fail "the last frame differs from the capture"; }
    ;;

  inner-swapchain_stuck)
    # A swapchain that stays out of date however often it is recreated: one clear error, exit 1.
    need_fault_lib
    set +e
    env LD_PRELOAD="$PRISM_VK_FAULT_LIB" PRISM_VK_FAULT='acquire:out_of_date@3+' timeout 120 "$view" --validate --frames 20 "${small[@]}" \
      >"$work/stdout" 2>"$work/stderr"
    rc=$?; set -e
    [ $rc -eq 1 ] || { cat "$work/stderr" >&2; fail "exit $rc, expected 1"; }
    [ "$(grep -c . "$work/stderr")" -eq 1 ] || { cat "$work/stderr" >&2; fail "not exactly one message"; }
    grep -q '^prism-view: error: frame 2: vkAcquireNextImageKHR still returns VK_ERROR_OUT_OF_DATE_KHR' "$work/stderr" ||
      { cat "$work/stderr" >&2; fail "the message does not say what and where"; }
    ;;

  inner-device_lost)
    need_fault_lib
    set +e
    env LD_PRELOAD="$PRISM_VK_FAULT_LIB" PRISM_VK_FAULT='submit:device_lost@30' timeout 120 "$view" --validate --frames 20 "${small[@]}" \
      --screenshot "$work/shot.png" >"$work/stdout" 2>"$work/stderr"
    rc=$?; set -e
    [ $rc -eq 1 ] || { cat "$work/stderr" >&2; fail "exit $rc, expected 1"; }
    [ "$(grep -c . "$work/stderr")" -eq 1 ] || { cat "$work/stderr" >&2; fail "not exactly one message"; }
    grep -q '^prism-view: error: frame [0-9]*: Vulkan device lost: vkQueueSubmit2' "$work/stderr" ||
      { cat "$work/stderr" >&2; fail "the message does not say what and where"; }
    [ ! -e "$work/shot.png" ] || fail "a screenshot was written after the device was lost"
    ;;

  inner-screenshot)
    set +e; "$view" --validate --frames 5 "${small[@]}" --screenshot "$work/shot.png" >"$work/stdout" 2>"$work/stderr"
    rc=$?; set -e
    [ $rc -eq 0 ] || { cat "$work/stderr" >&2; fail "prism-view exited $rc"; }
    grep -q 'Esc, Q' "$work/stdout" || fail "no key help printed"
    oiiotool --info "$work/shot.png" | grep -q '320 x  180, 3 channel, uint8 png' || fail "not a 320x180 PNG"
    # Not blank: some channel varies (standard deviation in 8-bit steps).
    stddev=$(oiiotool "$work/shot.png" --printstats | awk '/StdDev:/ {m = $3; for (i = 4; i <= 5; ++i) if ($i > m) m = $i; print m; exit}')
    awk -v s="$stddev" 'BEGIN { exit !(s > 8) }' || fail "the screenshot is blank (stddev $stddev of 255)"
    # What was presented is what the headless capture renders for the same frames.
    "$prism" capture --frames 5 "${small[@]}" --out "$work/capture.png" >/dev/null
    idiff -fail 0.004 "$work/shot.png" "$work/capture.png" >"$work/idiff" || { cat "$work/idiff" >&2; fail "presented != captured"; }
    ;;

  inner-gltf)
    # A glTF sample model as the viewer's scene: what it presents is what prism capture renders.
    model=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/assets/models/BoxTextured/BoxTextured.glb
    set +e; "$view" "$model" --validate --frames 5 "${small[@]}" --screenshot "$work/shot.png" >"$work/stdout" 2>"$work/stderr"
    rc=$?; set -e
    [ $rc -eq 0 ] || { cat "$work/stderr" >&2; fail "prism-view exited $rc"; }
    "$prism" capture --scene "$model" --frames 5 "${small[@]}" --out "$work/capture.png" >/dev/null 2>&1
    idiff -fail 0.004 "$work/shot.png" "$work/capture.png" >"$work/idiff" || { cat "$work/idiff" >&2; fail "presented != captured"; }
    ;;

  inner-resize)
    need xdotool
    start_view -- --validate --frames 80 "${small[@]}" --screenshot "$work/shot.png"
    xdotool windowsize "$wid" 400 240
    wait_for "$work/stdout" "resized to 400 x 240" 60
    xdotool windowsize "$wid" 240 160
    finish_view
    oiiotool --info "$work/shot.png" | grep -q '240 x  160' || fail "the last frame is not 240 x 160: $(oiiotool --info "$work/shot.png")"
    ;;

  inner-orbit)
    need xdotool
    start_view -- --validate --frames 40 "${small[@]}" --screenshot "$work/shot.png"
    xdotool mousemove --window "$wid" 160 90 mousedown 1 mousemove_relative 60 20 mouseup 1 click 4 click 4
    finish_view
    "$prism" capture --frames 40 "${small[@]}" --out "$work/capture.png" >/dev/null
    oiiotool --info "$work/shot.png" | grep -q '320 x  180' || fail "no 320 x 180 screenshot: $(oiiotool --info "$work/shot.png" 2>&1)"
    # idiff: 2 is FAILURE (the images differ beyond -fail); 0 or 1 would mean the same view, 3 and
    # above a size mismatch or an unreadable file, none of which shows that the camera moved.
    set +e; idiff -fail 0.004 "$work/shot.png" "$work/capture.png" >/dev/null; rc=$?; set -e
    [ $rc -eq 2 ] || fail "dragging and the wheel did not move the camera (idiff exit $rc)"
    ;;

  inner-keys)
    need xdotool
    start_view -- --validate "${small[@]}"
    key 1 2 3 f c s d h h g m bracketright bracketleft period comma
    wait_for "$work/stdout" "ior 1.33, roughness 0.05" 60  # the last material line but one (period)
    key p
    wait_for "$work/stdout" "probe 256" 60
    key r
    wait_for "$work/stdout" "shader reload (" 300
    key Escape
    finish_view
    grep -q 'shading: reflection' "$work/stdout" || fail "1 did not select reflection"
    grep -q 'shading: refraction' "$work/stdout" || fail "2 did not select refraction"
    # After 3 f c s d h: every option changed, in the one line the last of them printed.
    grep -qF 'shading: Fresnel mix, Schlick, box corrected, sphere map, no dispersion, no shadows' "$work/stdout" ||
      fail "3, F, C, S, D, H did not give mix, Schlick, box, sphere map, no dispersion, no shadows: $(grep 'shading:' "$work/stdout" | tail -n 1)"
    # H again (shadows back on), then G: from auto to shadow rays.
    grep -qF 'shading: Fresnel mix, Schlick, box corrected, sphere map, no dispersion, shadows (rays)' "$work/stdout" ||
      fail "H G did not give shadows by shadow rays: $(grep 'shading:' "$work/stdout" | tail -n 1)"
    # M (water), ] and [ (IOR up and back), . and , (roughness up and back), in that order.
    grep '^material ' "$work/stdout" | sed 's/^material [^:]*: //' >"$work/materials"
    printf '%s\n' 'ior 1.33, roughness 0.00' 'ior 1.34, roughness 0.00' 'ior 1.33, roughness 0.00' \
      'ior 1.33, roughness 0.05' 'ior 1.33, roughness 0.00' >"$work/materials.expected"
    diff "$work/materials.expected" "$work/materials" >&2 || fail "M ] [ . , did not edit the material as expected"
    ;;

  inner-reload_error)
    need xdotool
    cp -r "$(dirname "${BASH_SOURCE[0]}")/../../shaders" "$work/shaders"
    echo 'this is not GLSL' >>"$work/shaders/tonemap.comp"
    start_view PRISM_SHADER_SOURCE_DIR="$work/shaders" -- --validate "${small[@]}"
    key r
    wait_for "$work/stderr" "shader reload failed" 300
    for _ in $(seq 1 50); do
      xdotool getwindowname "$wid" | grep -qF 'shader error (see terminal)' && break
      sleep 0.2
    done
    xdotool getwindowname "$wid" | grep -qF 'shader error (see terminal)' || fail "title: $(xdotool getwindowname "$wid")"
    key q
    finish_view
    grep -q 'tonemap.comp' "$work/stderr" || fail "the glslang message does not name the shader"
    ;;

  no_display)
    rm -rf "$work" && mkdir -p "$work"
    for display in unset :4242; do
      set +e
      if [ $display = unset ]; then env -u DISPLAY -u WAYLAND_DISPLAY "$view" --frames 1 >"$work/stdout" 2>"$work/stderr"
      else env -u WAYLAND_DISPLAY DISPLAY=$display "$view" --frames 1 >"$work/stdout" 2>"$work/stderr"; fi
      rc=$?; set -e
      [ $rc -eq 1 ] || fail "DISPLAY $display: exit $rc, expected 1"
      grep -q '^prism-view: error: .*display' "$work/stderr" || { cat "$work/stderr" >&2; fail "DISPLAY $display: no message about the display"; }
      [ "$(grep -c . "$work/stderr")" -eq 1 ] || { cat "$work/stderr" >&2; fail "DISPLAY $display: more than one message"; }
    done
    ;;

  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
