#!/usr/bin/env bash
# Re-bless the golden images: renders every demo scene as the golden test does (tests/cli/
# run_cli_test.sh, case golden) and overwrites tests/golden/<scene>.png. Review the new images
# (git diff shows them changed) before committing them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
for scene in "$root"/assets/scenes/*.json; do
  name=$(basename "$scene" .json)
  "$root/build/apps/prism" capture --scene "$scene" --frames 3 --width 192 --height 108 \
    --out "$root/tests/golden/$name.png" >/dev/null
  echo "blessed tests/golden/$name.png"
done
