#!/usr/bin/env bash
# End-to-end tests of the prism CLI, as a user runs it.
# usage: run_cli_test.sh CASE PRISM_BINARY WORK_DIR DATA_DIR
set -euo pipefail
case_name=$1 prism=$2 work=$3/$1 data=$4
rm -rf "$work" && mkdir -p "$work"
small=(--width 160 --height 90)
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_error() {  # expect_error "message fragment" args...
  local fragment=$1; shift
  set +e; "$prism" "$@" >"$work/stdout" 2>"$work/stderr"; local rc=$?; set -e
  [ $rc -ne 0 ] || fail "expected a non-zero exit for: $*"
  [ $rc -lt 128 ] || fail "crashed (exit $rc) for: $*"
  grep -qF -- "$fragment" "$work/stderr" || { cat "$work/stderr" >&2; fail "stderr lacks '$fragment'"; }
  [ "$(grep -c . "$work/stderr")" -le 2 ] || { cat "$work/stderr" >&2; fail "more than one clear message"; }
}

case $case_name in
  capture_png)
    "$prism" capture --validate --frames 3 "${small[@]}" --out "$work/frame.png" | tee "$work/log"
    oiiotool --info "$work/frame.png" | grep -q '160 x   90, 3 channel, uint8 png' || fail "not a 160x90 PNG"
    grep -q 'probe render' "$work/log" && grep -q 'shade' "$work/log" && grep -q 'cpu frame' "$work/log" || fail "no timings printed"
    # A PNG needs the display image only: the tone map runs in the shading pass, no pass of its own.
    grep -q '^tone map: fused into the shading pass' "$work/log" || fail "the tone map was not fused"
    ! grep -q '^  tonemap ' "$work/log" || fail "a tone-mapping pass ran as well"
    "$prism" capture --frames 3 "${small[@]}" --tonemap pass --out "$work/pass.png" >"$work/pass.log"
    grep -q '^tone map: its own pass (--tonemap pass)' "$work/pass.log" && grep -q '^  tonemap ' "$work/pass.log" ||
      fail "--tonemap pass did not run the pass"
    # The demo's six objects are all in view, its three small spheres drawn as outlines; its sharp levels are filtered whole unless asked.
    grep -q '^objects: 6 of 6 drawn in the last frame (0 wholly outside the view; 3 spheres as their outline)' "$work/log" || fail "no objects line"
    "$prism" capture --frames 2 "${small[@]}" --no-sphere-outlines --out "$work/tessellated.png" >"$work/tessellated.log"
    grep -q '^objects: 6 of 6 drawn in the last frame (0 wholly outside the view; 0 spheres as their outline)' "$work/tessellated.log" ||
      fail "--no-sphere-outlines drew an outline"
    grep -q '^filter: every level whole every frame' "$work/log" || fail "the sharp levels were sliced by default"
    # The probe render renders again only the rows that what moved (the demo's four orbiting objects) may change.
    rendered=$(sed -n 's/^probe render: its last render rendered \([0-9]*\) of 12288 rows of texels, those that 4 moved objects may change.*/\1/p' "$work/log")
    [ -n "$rendered" ] && [ "$rendered" -gt 0 ] && [ "$rendered" -lt 6144 ] || fail "the probe render kept no texels (or said nothing)"
    "$prism" capture --frames 3 "${small[@]}" --every-probe-texel --out "$work/every.png" >"$work/every.log"
    grep -q '^probe render: its last render rendered [0-9]* of 12288 rows of texels, every row with a hit (--every-probe-texel)' "$work/every.log" ||
      fail "--every-probe-texel kept texels"
    idiff -fail 0 -failpercent 0 "$work/frame.png" "$work/every.png" >/dev/null || fail "--every-probe-texel changed the image"
    "$prism" capture --validate --frames 4 "${small[@]}" --filter-slices 3 --out "$work/sliced.png" >"$work/sliced.log"
    grep -q '^filter: levels 1, 2, 3: 2 of their 6 faces a frame' "$work/sliced.log" || fail "--filter-slices 3 did not slice levels 1-3"
    expect_error "--filter-slices" capture "${small[@]}" --filter-slices 4 --out "$work/x.png"
    ;;
  capture_exr)
    "$prism" capture --validate --frames 2 "${small[@]}" --out "$work/frame.exr" >"$work/log"
    grep -q '^tone map: its own pass (an HDR output)' "$work/log" || fail "an EXR capture fused the tone map"
    info=$(oiiotool --info -v "$work/frame.exr")  # (whole: grep -q on a pipe can end it early, see help)
    grep -q 'half' <<<"$info" || fail "EXR is not half float"
    # HDR: the sun-lit scene has radiance above 1 somewhere
    # ("Stats Max: R G B (half)": the largest of the three channels, as a number)
    max=$(oiiotool "$work/frame.exr" --printstats | awk '/Stats Max:/ { m = $3; if ($4 > m) m = $4; if ($5 > m) m = $5; print m + 0; exit }')
    [ -n "$max" ] || fail "no statistics for the EXR"
    awk -v m="$max" 'BEGIN { exit !(m + 0 > 1.0) }' || fail "EXR max $max is not HDR"
    ;;
  capture_deterministic)
    "$prism" capture --frames 4 "${small[@]}" --out "$work/a.png" >/dev/null
    "$prism" capture --frames 4 "${small[@]}" --out "$work/b.png" >/dev/null
    idiff -fail 0 -failpercent 0 "$work/a.png" "$work/b.png" >/dev/null || fail "two identical runs differ"
    # The probe's rays testing every object instead of their tile's (the probe's tiles are conservative).
    "$prism" capture --frames 4 "${small[@]}" --no-probe-tiles --out "$work/untiled.png" >/dev/null
    idiff -fail 0 -failpercent 0 "$work/a.png" "$work/untiled.png" >/dev/null || fail "--no-probe-tiles changed the image"
    "$prism" capture --frames 60 "${small[@]}" --out "$work/c.png" >/dev/null
    if idiff "$work/a.png" "$work/c.png" >/dev/null; then fail "frame 60 equals frame 4: nothing animated"; fi
    ;;
  bad_scene)
    printf '{"environment": {"color": [0,0,0]}, "materials": {"m": {"roughness": 2}}}' >"$work/bad.json"
    expect_error "materials.m.roughness" capture --scene "$work/bad.json" --out "$work/x.png"
    printf '{"environment": {"color": [0,0,0]}, "probe": {"size": 100000}}' >"$work/big.json"
    expect_error "probe.size" capture --scene "$work/big.json" --out "$work/x.png"
    printf '{"environment": {"color": [0,0,0]}, "probe": {"size": 40000}}' >"$work/device.json"
    expect_error "maxImageDimensionCube" capture --scene "$work/device.json" --out "$work/x.png"
    [ ! -e "$work/x.png" ] || fail "an output was written for a bad scene"
    ;;
  missing_scene)
    expect_error "no_such_scene.json" capture --scene "$work/no_such_scene.json" --out "$work/x.png"
    printf '{"environment": {"file": "gone.hdr"}}' >"$work/s.json"
    expect_error "gone.hdr" capture --scene "$work/s.json" --out "$work/x.png"
    printf 'not an image' >"$work/corrupt.hdr"
    printf '{"environment": {"file": "corrupt.hdr"}}' >"$work/c.json"
    expect_error "corrupt.hdr" capture --scene "$work/c.json" --out "$work/x.png"
    [ ! -e "$work/x.png" ] || fail "an output was written"
    ;;
  bad_extension)
    expect_error "unsupported output format" capture "${small[@]}" --out "$work/frame.bmpx"
    expect_error "does not exist" capture "${small[@]}" --out "$work/no/dir/frame.png"
    ;;
  no_partial_output)
    mkdir "$work/frame.png"  # the target is a directory: the write must fail cleanly
    expect_error "cannot write image" capture "${small[@]}" --out "$work/frame.png"
    [ "$(ls -A "$work" | grep -v -e '^frame.png$' -e '^stdout$' -e '^stderr$' | wc -l)" -eq 0 ] || fail "temporary file left: $(ls -A "$work")"
    ;;
  bake)
    "$prism" bake --validate --env "$data/tiny_latlong.exr" --size 8 --out "$work/baked.exr" | tee "$work/log"
    oiiotool --info -v "$work/baked.exr" >"$work/info"
    grep -q 'tile' "$work/info" || fail "not tiled"
    grep -q 'MIP-map' "$work/info" || fail "not mip-mapped"
    grep -q 'textureformat: "CubeFace Environment"' "$work/info" || fail "envmap is not cube"
    grep -q 'roughness: 0, 0.333333, 0.666667, 1' "$work/info" || { cat "$work/info"; fail "roughness attribute"; }
    grep -q 'irradianceSH:' "$work/info" || fail "no irradianceSH attribute"
    grep -q 'prefilter 3' "$work/log" || fail "no per-level timings"
    ;;
  bake_errors)
    expect_error "must be a power of two" bake --env "$data/tiny_latlong.exr" --size 12 --out "$work/x.exr"
    expect_error "OpenEXR cube map (.exr)" bake --env "$data/tiny_latlong.exr" --size 8 --out "$work/x.png"
    printf 'junk' >"$work/junk.hdr"
    expect_error "junk.hdr" bake --env "$work/junk.hdr" --size 8 --out "$work/x.exr"
    expect_error "no kernels for a chain of 13 levels" bake --env "$data/tiny_latlong.exr" --size 4096 --method kernel --out "$work/x.exr"
    # The quadrature at the smallest kappa runs out of lavapipe's loop budget (shaders/loop_budget.glsl):
    # refused, not written with wrong texels. (A device without that budget bakes it.)
    root=$(cd "$(dirname "$0")/../.." && pwd)
    if grep -q llvmpipe <<<"$("$prism" bake --env "$data/tiny_latlong.exr" --size 8 --out "$work/probe.exr")"; then
      expect_error "raise --kappa" bake --env "$root/assets/env/rooitou_park_1k.hdr" --size 64 --kappa 0.01 --out "$work/x.exr"
    fi
    [ ! -e "$work/x.exr" ] || fail "an output was written"
    ;;
  dump_probe)
    "$prism" capture --validate --frames 2 "${small[@]}" --out "$work/frame.png" --dump-probe "$work/probe.exr" >/dev/null
    info=$(oiiotool --info -v "$work/probe.exr")
    grep -q 'textureformat: "CubeFace Environment"' <<<"$info" || fail "probe dump is not a cube map"
    grep -q '128 x  768' <<<"$info" || fail "probe dump is not 128 x 768"
    ;;
  golden_*)
    # A demo scene against its committed golden image (re-bless: scripts/bless.sh). Tolerance: a
    # pixel fails above 0.03 (8 of 255) in some channel; the test fails when more than 0.5 % of the
    # pixels fail or any differs by more than 0.25. On failure the scaled difference is written
    # next to the capture ($work/diff.png) and the paths are printed.
    scene=${case_name#golden_}
    root=$(cd "$(dirname "$0")/../.." && pwd)
    source "$root/tests/golden/golden.sh"
    "$prism" capture --validate --scene "$root/assets/scenes/$scene.json" "${golden_capture_args[@]}" \
      --out "$work/$scene.png" >/dev/null
    # idiff exits 0 (identical within -warn), 1 (WARNING: differences within the tolerance) or 2 and
    # above (FAILURE, different sizes, unreadable): a warning passes.
    set +e
    idiff -fail 0.03 -failpercent 0.5 -hardfail 0.25 -abs -scale 4 -o "$work/diff.png" \
      "$work/$scene.png" "$root/tests/golden/$scene.png"
    rc=$?
    set -e
    [ $rc -le 1 ] || fail "$scene differs from tests/golden/$scene.png (capture $work/$scene.png, difference x4 $work/diff.png)"
    ;;
  bench)
    # The quick prefilter sweep writes its table, CSV, JSON and picture; every setting has a row per
    # level with finite errors; the baseline runs first; a malformed setting is one clear message.
    "$prism" bench --quick --part prefilter --runs 1 --out-dir "$work" >"$work/table"
    for f in prefilter_bench.csv prefilter_bench.json prefilter_speed_vs_error.png; do [ -s "$work/$f" ] || fail "no $f"; done
    oiiotool --info "$work/prefilter_speed_vs_error.png" | grep -q 'png' || fail "the picture is not a PNG"
    head -1 "$work/prefilter_bench.csv" | grep -q '^env,method,samples,growth,bright,bright_listed,split_ms,' || fail "CSV header"
    # 2 environments x 8 settings x 5 levels (16 per face), one header line
    [ "$(wc -l <"$work/prefilter_bench.csv")" -eq 81 ] || fail "expected 80 CSV rows, got $(($(wc -l <"$work/prefilter_bench.csv") - 1))"
    # column 12 the time, 13 the relative RMSE, 14 and 15 the energy errors
    awk -F, 'NR > 1 && !($12 > 0 && $13 >= 0 && $13 < 10 && $14 > -1 && $14 < 1 && $15 > -1 && $15 < 1) { bad = 1 } END { exit bad }' \
        "$work/prefilter_bench.csv" || fail "a time or an error that is not finite"
    sed -n 2p "$work/table" | grep -q 'importance  *1024 ' || fail "the baseline is not the first row"
    grep -q 'importance+split  *48  *2  *128' "$work/table" || fail "no row for the previous default setting (48 x 2 + auto)"
    grep -q 'importance+split  *24/48  *2  *128' "$work/table" || fail "no row for the default setting (24 at level 1, 48 x 2 + auto)"
    # the first level's own count: its rows carry it in the CSV's last column, level 1 faster than 48's
    awk -F, 'NR > 1 && $2 == "importance+split" && $3 == 48 && $16 == 24 { n++ } END { exit n != 10 }' "$work/prefilter_bench.csv" ||
      fail "the default's rows do not say 24 samples at level 1"
    grep -q 'quadrature  *0  *1  *0' "$work/table" || fail "no row for bake's quadrature"
    "$prism" bench --part prefilter --runs 1 --settings importance:16x2+auto --source-size 16 --output-size 8 >"$work/custom"
    # the header, the baseline and the one setting per environment, the note on the reference (2 lines)
    [ "$(grep -c . "$work/custom")" -eq 9 ] || fail "a custom sweep has the baseline and its one setting per environment"
    expect_error "bench setting 'importance:12q'" bench --part prefilter --settings importance:12q
    expect_error "bench setting 'importance:24/'" bench --part prefilter --settings importance:24/
    # The bright list in blocks: its rows say the block (the table's "128@2", the CSV's last column).
    "$prism" bench --part prefilter --runs 1 --settings importance:16x2+auto@2 --source-size 16 --output-size 8 --out-dir "$work" >"$work/blocks"
    grep -q 'importance+split  *16  *2  *128@2 ' "$work/blocks" || fail "no row for the list in blocks of 2"
    awk -F, 'NR > 1 && $2 == "importance+split" && $17 != 2 { bad = 1 } END { exit bad }' "$work/prefilter_bench.csv" ||
      fail "the CSV does not say blocks of 2"
    expect_error "bench setting 'importance:16x2+auto@3'" bench --part prefilter --settings importance:16x2+auto@3
    expect_error "bench setting 'importance:16x2+auto@0'" bench --part prefilter --settings importance:16x2+auto@0
    expect_error "bench setting 'importance:16+auto+64'" bench --part prefilter --settings importance:16+auto+64
    # The object sweep: a row per scene size with finite times, the scenes it measured written
    # beside its CSV and JSON (a capture of the largest runs, validation-clean).
    "$prism" bench --quick --part objects --runs 1 --out-dir "$work" >"$work/objects"
    for f in object_bench.csv object_bench.json objects_1.json objects_8.json objects_32.json; do [ -s "$work/$f" ] || fail "no $f"; done
    [ "$(wc -l <"$work/object_bench.csv")" -eq 4 ] || fail "expected 3 rows of the object sweep"
    awk -F, 'NR > 1 && !($5 > 0 && $6 > 0 && $7 >= $5 + $6 && $8 > 0 && $9 > 0 && $10 > 0) { bad = 1 } END { exit bad }' "$work/object_bench.csv" ||
        fail "an object sweep time that is not positive, or a frame shorter than its passes"
    grep -q '^ *32  *320x180  *128 ' "$work/objects" || fail "no row for 32 objects"
    "$prism" capture --scene "$work/objects_32.json" --width 32 --height 18 --validate --out "$work/objects_32.png" >/dev/null ||
        fail "the object sweep's scene does not render"
    # The floors: each floor measured, each pass of the demo's frame next to a positive floor (its
    # Vulkan use is checked under validation by GpuTest.FloorsAreMeasuredOverEveryTexel).
    "$prism" bench --quick --part floors --runs 1 --out-dir "$work" >"$work/floors"
    for f in floor_bench.csv floor_bench.json; do [ -s "$work/$f" ] || fail "no $f"; done
    for w in 'submit and wait' 'dispatch' 'texel store' 'cube sample' 'ray against 5 spheres' 'fragment: the sky alone'; do
      grep -q "^floor,\"$w" "$work/floor_bench.csv" || fail "no floor '$w'"
    done
    for p in 'probe render' 'probe mips' 'prefilter 1' 'shade' 'tonemap'; do
      grep -q "^pass,\"$p\"" "$work/floor_bench.csv" || fail "no row for the pass '$p'"
    done
    awk -F, '($1 == "pass" && !($5 > 0 && $7 > 0)) || ($1 == "floor" && !($5 > 0 && $6 >= 0)) { bad = 1 } END { exit bad }' \
        "$work/floor_bench.csv" || fail "a floor or a pass time that is not positive"
    # The frame both ways the tone map runs, each a positive time.
    [ "$(awk -F, '$1 == "frame" && $5 > 0' "$work/floor_bench.csv" | wc -l)" -eq 2 ] || fail "not the frame's two rows"
    grep -q '^pass,"shade (tone map fused)"' "$work/floor_bench.csv" || fail "no row for the fused shading pass"
    # Time slicing against updating every frame (quick: 2 faces a frame, and the sharp levels over 3
    # frames): 6 timed frames each; the cube filtered on each cycle's last frame (3 frames a cycle:
    # twice; every frame 6, and so with the sharp levels sliced); the every-frame images are the
    # reference (0 error), the sliced ones lag behind a moving scene (an error above 0, the worst
    # frame's at least the mean), a frame at least its probe work.
    "$prism" bench --quick --part slicing --out-dir "$work" >"$work/slicing"
    for f in slicing_bench.csv slicing_bench.json; do [ -s "$work/$f" ] || fail "no $f"; done
    head -1 "$work/slicing_bench.csv" | grep -q '^setting,faces_per_frame,frames,width,height,probe_size,filter_frames,' || fail "slicing CSV header"
    [ "$(wc -l <"$work/slicing_bench.csv")" -eq 4 ] || fail "expected 3 rows of the quick slicing sweep"
    for row in 'every frame,6,6,320,180,128,6,' 'sliced 2/frame,2,6,320,180,128,2,' 'sharp levels /3,6,6,320,180,128,6,'; do
      grep -q "^$row" "$work/slicing_bench.csv" || fail "no slicing row '$row' (frames and filtering frames as the cycle says)"
    done
    awk -F, 'NR > 1 && !($8 > 0 && $9 >= $8 && $8 >= $10 && $10 > 0 && $11 >= $10 && $13 >= $12 && ($2 == 6 && $15 == 1 ? $13 == 0 : $12 > 0)) { bad = 1 }
             END { exit bad }' "$work/slicing_bench.csv" || fail "a slicing time or error out of order"
    for row in 'sliced 2/frame' 'sharp levels /3'; do
      grep -q "^$row .*\\(yes\\|no\\)\$" "$work/slicing" || fail "the slicing table does not say whether the tolerance holds ($row)"
    done
    # Startup (quick: the demo at 160x90, the default path): its pipelines counted (the demo makes
    # more than ten), their times positive, the first frame longer than their creation and a later frame.
    "$prism" bench --quick --part startup --runs 1 --out-dir "$work" >"$work/startup"
    for f in startup_bench.csv startup_bench.json; do [ -s "$work/$f" ] || fail "no $f"; done
    head -1 "$work/startup_bench.csv" | grep -q '^scene,specialization,width,height,runs,pipelines,specialize_ms,create_ms,first_frame_ms,later_frame_ms$' ||
      fail "startup CSV header"
    [ "$(wc -l <"$work/startup_bench.csv")" -eq 2 ] || fail "expected 1 row of the quick startup part"
    grep -q '^dynamic.json,SPIRV-Tools,160,90,1,' "$work/startup_bench.csv" || fail "no startup row for the demo"
    awk -F, 'NR > 1 && !($6 > 10 && $7 > 0 && $8 > 0 && $9 > $8 && $9 > $10 && $10 > 0) { bad = 1 } END { exit bad }' \
        "$work/startup_bench.csv" || fail "a startup count or time out of order"
    ;;
  gltf_scene)
    # The shipped glTF sample models as scenes (their own materials, cameras; the default studio
    # environment), validation-clean; the glTF options' mistakes.
    root=$(cd "$(dirname "$0")/../.." && pwd)
    for model in BoxTextured/BoxTextured.glb Cameras/Cameras.gltf; do
      name=$(basename "$model")
      "$prism" capture --validate --scene "$root/assets/models/$model" --frames 2 "${small[@]}" --out "$work/$name.png" \
        >"$work/$name.log" 2>"$work/$name.err" || { cat "$work/$name.err" >&2; fail "capture of $model"; }
      oiiotool --info "$work/$name.png" | grep -q '160 x   90' || fail "$name: not a 160x90 PNG"
      grep -q 'probe render' "$work/$name.log" || fail "$name: no timings"
    done
    # Box Textured's one texture is its base colour's, which is applied: no warning about it.
    ! grep -q 'not applied' "$work/BoxTextured.glb.err" || fail "BoxTextured: $(cat "$work/BoxTextured.glb.err")"
    "$prism" capture --scene "$root/assets/models/Cameras/Cameras.gltf" --env "$data/tiny_latlong.exr" --probe 0.5,0.5,0 \
      --frames 1 "${small[@]}" --out "$work/env.png" >/dev/null
    expect_error "--env and --probe are for glTF scenes" capture --env "$data/tiny_latlong.exr" "${small[@]}" --out "$work/x.png"
    expect_error "not a finite number" capture --scene "$root/assets/models/Cameras/Cameras.gltf" --probe 0,nan,0 "${small[@]}" --out "$work/x.png"
    printf '{"asset": {"version": "2.0"}, "extensionsRequired": ["EXT_unknown_thing"], "extensionsUsed": ["EXT_unknown_thing"]}' >"$work/required.gltf"
    expect_error "required.gltf: requires the glTF extension EXT_unknown_thing" capture --scene "$work/required.gltf" "${small[@]}" --out "$work/x.png"
    [ ! -e "$work/x.png" ] || fail "an output was written"
    ;;
  bad_numbers)
    # Non-finite numbers are refused where they enter (CLI::Range alone lets NaN through).
    for v in nan NaN inf -inf; do
      expect_error "not a finite number" capture "${small[@]}" --dt "$v" --out "$work/x.png"
    done
    expect_error "not a finite number" capture "${small[@]}" --growth nan --out "$work/x.png"
    expect_error "not a number" capture "${small[@]}" --dt 1/60 --out "$work/x.png"
    expect_error "not in range" capture "${small[@]}" --dt -1 --out "$work/x.png"
    expect_error "--bright-block" capture "${small[@]}" --bright-block 3 --out "$work/x.png"
    expect_error "not a finite number" bake --env "$data/tiny_latlong.exr" --size 8 --growth nan --out "$work/x.exr"
    [ ! -e "$work/x.png" ] && [ ! -e "$work/x.exr" ] || fail "an output was written"
    ;;
  help)
    # (Read whole first: grep -q stops at its match, and the help still being written would then
    # die of SIGPIPE, which pipefail reports as a failure.)
    top=$("$prism" --help); capture_help=$("$prism" capture --help)
    grep -q capture <<<"$top" || fail "--help does not list capture"
    grep -q -- '--frames' <<<"$capture_help" || fail "capture --help lacks --frames"
    set +e; "$prism" >/dev/null 2>&1; rc=$?; set -e
    [ $rc -ne 0 ] || fail "no subcommand should be an error"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
