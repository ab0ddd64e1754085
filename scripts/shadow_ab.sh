#!/usr/bin/env bash
# The shading pass's shadow techniques side by side (docs/BENCHMARKS.md, *Shadows*): for each
# scene, captures at 1280x720 with shadow rays, shadow maps of 2048, 1024 and 512 texels, and no
# shadows, RUNS alternating rounds of 8 frames each; prints the median of the rounds' medians for
# the shadow-map pass and the shading pass, and each image's display RMSE and share of differing
# pixels against the shadow rays' image (OpenImageIO idiff), the rays being exact for punctual
# lights. Usage: scripts/shadow_ab.sh [RUNS] [SCENE.json ...] (default 3, dynamic, meshes, local).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-3}
shift || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=("$root/assets/scenes/dynamic.json" "$root/assets/scenes/meshes.json" "$root/assets/scenes/local.json")
prism="$root/build/apps/prism"
[ -x "$prism" ] || "$root/scripts/build.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
configs=("rays|--shadows rays" "map 2048|--shadows map --shadow-map-size 2048" "map 1024|--shadows map --shadow-map-size 1024"
         "map 512|--shadows map --shadow-map-size 512" "none|--no-shadows")
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .json)
  for ((r = 0; r < runs; ++r)); do
    for i in "${!configs[@]}"; do
      # shellcheck disable=SC2086
      "$prism" capture --scene "$scene" --frames 8 ${configs[$i]#*|} --out "$work/$name.$i.png" >"$work/$name.$i.$r.txt"
    done
  done
  echo "## $name"
  echo "| shading pass | shadow maps ms | shade ms | display RMSE against rays | pixels that differ |"
  echo "|---|---|---|---|---|"
  for i in "${!configs[@]}"; do
    maps=$(cat "$work/$name.$i".*.txt | awk '$1 == "shadow" && $2 == "maps" {print $3}')
    [ -z "$maps" ] || maps=$(echo "$maps" | median)
    shade=$(cat "$work/$name.$i".*.txt | awk '$1 == "shade" {print $2}' | median)
    err=$(idiff -a -v "$work/$name.0.png" "$work/$name.$i.png" 2>&1 || true)
    rmse=$(echo "$err" | awk '/RMS error/ {print $4}')
    share=$(echo "$err" | awk '/over 1e-06/ {gsub(/[()]/, "", $3); print $3; exit}')
    echo "| ${configs[$i]%%|*} | ${maps:-—} | $shade | ${rmse:-0} | ${share:-0%} |"
  done
  echo
done
