#!/usr/bin/env bash
# The main job, from a fresh clone: install, build, then run prism with the given arguments, e.g.
#   scripts/prism.sh capture --frames 60 --out capture.png
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
exec "${PRISM_BUILD_DIR:-$root/build}/apps/prism" "$@"
