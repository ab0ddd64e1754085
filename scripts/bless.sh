#!/usr/bin/env bash
# Re-bless the golden images: renders every demo scene as the golden test does (tests/cli/
# run_cli_test.sh, case golden; both take the capture's arguments from tests/golden/golden.sh) and
# overwrites tests/golden/<scene>.png. Review the new images
# (git diff shows them changed) before committing them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
source "$root/tests/golden/golden.sh"
for scene in "$root"/assets/scenes/*.json; do
  name=$(basename "$scene" .json)
  "$root/build/apps/prism" capture --scene "$scene" "${golden_capture_args[@]}" \
    --out "$root/tests/golden/$name.png" >/dev/null
  echo "blessed tests/golden/$name.png"
done
